// The four maps a grasp network predicts and is trained on, under one name whatever holds them:
// cv::Mat planes of one image (targets drawn from rectangles, a network's output read back) or
// tensors [N, 1, H, W] (a model's forward pass, a batch's targets).
#pragma once

namespace vqgrasp::grasp {

template <typename Map>
struct NetworkMaps {
  Map quality;  ///< grasp quality Q in [0, 1]
  Map cos2;     ///< cos(2 angle); 1 where no grasp is drawn (angle 0), as in GGCNN
  Map sin2;     ///< sin(2 angle)
  Map width;    ///< opening / width_scale, in [0, 1] for targets
};

}  // namespace vqgrasp::grasp
