// A sample's id across folders, and loading its image and depth from its files.
#include "vqgrasp/data/sample.hpp"

#include <opencv2/imgcodecs.hpp>

#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {

std::string image_id(const std::string& folder, const std::string& name) {
  return folder.empty() ? name : folder + "/" + name;
}

cv::Mat load_image(const Sample& sample) {
  cv::Mat image = cv::imread(sample.files.rgb.string(), cv::IMREAD_COLOR);
  if (image.empty()) throw FileError(sample.files.rgb.string(), "cannot read image");
  return image;
}

cv::Mat load_depth(const Sample& sample) {
  if (!sample.files.depth.empty()) return inpaint_depth(read_depth_tiff(sample.files.depth));
  if (!sample.files.point_cloud.empty())
    return inpaint_depth(
        read_point_cloud_depth(sample.files.point_cloud, load_image(sample).size()));
  throw FileError(sample.files.rgb.string(),
                  "sample " + sample.name +
                      " has neither a depth image (d.tiff, _perfect_depth.tiff or "
                      "_stereo_depth.tiff as asked) nor a point cloud");
}

}  // namespace vqgrasp::data
