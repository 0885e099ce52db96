// The C++ side of docs/python.md's binding benchmark: GraspDetector::detect on one image, as
// model.detect calls it, timed over N calls after one warm-up; prints the mean and every
// call's milliseconds as JSON. Usage: bench_detect_cpp CHECKPOINT IMAGE [DEPTH] [N].
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/detect/detection_window.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_detect_cpp CHECKPOINT IMAGE [DEPTH|-] [N]\n");
    return 2;
  }
  try {
    const vqgrasp::detect::GraspDetector detector(argv[1]);
    const cv::Mat image = cv::imread(argv[2], cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error(std::string(argv[2]) + ": not a readable image");
    const cv::Mat depth = argc > 3 && std::string(argv[3]) != "-"
                              ? vqgrasp::data::read_depth_tiff(argv[3])
                              : cv::Mat();
    const int n = argc > 4 ? std::atoi(argv[4]) : 50;
    vqgrasp::detect::detect_in_window(detector, image, depth);  // warm-up
    std::vector<double> ms;
    for (int i = 0; i < n; ++i) {
      const auto start = std::chrono::steady_clock::now();
      vqgrasp::detect::detect_in_window(detector, image, depth);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    }
    const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / n;
    std::printf("{\"calls\": %d, \"mean_ms\": %.6f, \"times_ms\": [", n, mean);
    for (int i = 0; i < n; ++i) std::printf("%s%.6f", i ? ", " : "", ms[i]);
    std::printf("]}\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_detect_cpp: error: %s\n", e.what());
    return 1;
  }
}
