// Crop, augment, normalise and draw targets for one sample.
#include "vqgrasp/data/sample_prep.hpp"

namespace vqgrasp::data {

PreparedSample prepare_sample(const Sample& sample, const SampleOptions& options, bool labelled,
                              Generator& rng) {
  const cv::Mat image = load_image(sample);
  const bool use_grasps = labelled && !sample.positives.empty();
  const cv::Point2d centre = use_grasps
                                 ? grasp::mean_centre(sample.positives)
                                 : cv::Point2d((image.cols - 1) / 2.0, (image.rows - 1) / 2.0);
  PreparedSample out{
      CropTransform::random(centre, image.size(), options.crop, rng), {}, labelled, {}, {}};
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
