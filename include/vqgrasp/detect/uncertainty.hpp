// How sure a grasp network is of an image: the height of the highest peak of its post-processed
// Q map (the lower, the less sure), and the order that puts the images it is least sure of
// first. The labelling tool orders the images to label next by it (docs/labelling.md), and a
// sweep can label the images a cell's network is least sure of (train/ratio_sweep.hpp).
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/detect/detector.hpp"

namespace vqgrasp::detect {

/// The maximum of the detection's post-processed Q map (near [0, 1] for a trained network).
double quality_peak(const Detection& detection);

/// Sorts `items` by peaks[item], lowest first; items without a peak (NaN) after every item with
/// one; ties keep their order. ValueError for an item >= peaks.size().
void sort_least_sure_first(std::vector<std::size_t>& items, const std::vector<double>& peaks);

/// The images at `indices` of `dataset`, least sure first by `detector`: each detected as the
/// labelling tool detects an unlabelled image, its labels unused (the window about the image
/// centre; a Jacquard image whole), with a progress line on stderr.
std::vector<std::size_t> least_sure_first(const GraspDetector& detector,
                                          const data::GraspDataset& dataset,
                                          std::vector<std::size_t> indices);

}  // namespace vqgrasp::detect
