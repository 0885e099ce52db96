// Crop, augment, normalise and draw targets for one sample.
#include "vqgrasp/data/sample_prep.hpp"

#include <algorithm>

namespace vqgrasp::data {

PreparedSample prepare_sample(const Sample& sample, const SampleOptions& options, bool labelled,
                              Generator& rng) {
  const cv::Mat image = load_image(sample);
  const cv::Point2d image_centre((image.cols - 1) / 2.0, (image.rows - 1) / 2.0);
  CropOptions crop = options.crop;
  cv::Point2d centre = image_centre;
  if (sample.framing == Framing::kWholeImage) {
    crop.output_size = crop.output_size > 0 ? crop.output_size : crop.crop_size;
    crop.crop_size = std::max(image.cols, image.rows);
  } else if (labelled && !sample.positives.empty()) {
    centre = grasp::mean_centre(sample.positives);
  }
  PreparedSample out{CropTransform::random(centre, image.size(), crop, rng), {}, labelled, {}, {}};
  const int size = out.transform.output_size();
  cv::Mat rgb, depth;
  if (needs_rgb(options.input)) rgb = normalise_rgb(out.transform.warp(image));
  if (needs_depth(options.input)) depth = normalise_depth(out.transform.warp(load_depth(sample)));
  out.input.resize(static_cast<std::size_t>(input_channels(options.input)) * size * size);
  write_planes(options.input, rgb, depth, out.input.data());
  if (labelled) {
    for (const grasp::GraspRectangle& r : sample.positives)
      out.positives.push_back(out.transform.apply(r));
    out.targets = grasp::network_targets(grasp::draw_targets(out.positives, {size, size}),
                                         options.width_scale);
  }
  return out;
}

}  // namespace vqgrasp::data
