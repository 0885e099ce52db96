// vqgrasp_bench: per model at 300x300 RGB, inference (batch 1), a training step (batch 8,
// forward + backward + Adam) and, for the grasp models, detection end to end (GraspDetector on a
// 640x480 synthetic scene: the 300-pixel window cropped and resized to the input size,
// normalised, the network, GGCNN's post-processing and the peak search) and prediction from a
// file (the same with the PNG read from disk every call, as predict_grasp does) for GGCNN,
// GGCNN2, the VQ-VAE (phase 1) and RGGCNN2 (phase 2: frozen encoder and quantizer, trained
// decoder and GGCNN2), in ms per image and GFLOP/s, with peak memory (of the process, and of
// the tensors alone with and without the storage cache's free blocks), beside the machine's Eigen
// float matrix-multiply rate (2048^3, same threads) measured in the same process just before the
// workload (each record carries its own rate, since the machines are shared and noisy) and the
// machine's FMA peak (cpu_peak.hpp). Each workload runs in a child process of its own, so its
// peak RSS is its own. GR-ConvNet3 (RGB-D) and RGGCNN (phase 2) are timed too.
//
//   vqgrasp_bench [--model M] [--workload inference|train_step|detect|predict] [--batch B]
//                 [--size S] [--repetitions R] [--threads T] [--image PNG] [--profile] [--json]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cpu_peak.hpp"
#include "detection_cli.hpp"
#include "tool_app.hpp"
#include "vqgrasp/core/allocator.hpp"
#include "vqgrasp/core/autograd.hpp"
#include "vqgrasp/core/profiler.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/data/synthetic_scene.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/models/cascade.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/optim/adam.hpp"
#include "vqgrasp/support/error.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/train/losses.hpp"

namespace {
using namespace vqgrasp;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

const std::vector<std::string> kModels = {"ggcnn", "ggcnn2", "grconvnet3",
                                          "vqvae", "rggcnn", "rggcnn2"};
const std::vector<std::string> kWorkloads = {"inference", "train_step", "detect", "predict"};

bool has_workload(const std::string& model, const std::string& workload) {
  if (model == "vqvae") return workload != "detect" && workload != "predict";  // finds no grasps
  // GR-ConvNet3 needs depth, which predict's image file does not carry.
  return model != "grconvnet3" || workload != "predict";
}

struct Settings {
  std::string model, workload;
  int batch = 0;  // 0: 1 for inference, 8 for a training step
  int size = 300;
  int repetitions = 10;
  bool profile = false;
  bool json = false;
  std::string image;  // predict's PNG ("": the synthetic scene, written to a temporary file)
};

double matmul_gflops() {
  const int n = 2048;
  Eigen::setNbThreads(num_threads());
  Eigen::MatrixXf a = Eigen::MatrixXf::Random(n, n), b = Eigen::MatrixXf::Random(n, n), c(n, n);
  c.noalias() = a * b;  // warm-up
  double best = 1e30;
  for (int r = 0; r < 3; ++r) {
    const auto start = Clock::now();
    c.noalias() = a * b;
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return 2.0 * n * n * n / best * 1e-9;
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// `image` as a PNG in the temporary folder, removed when the last copy of the handle goes.
std::shared_ptr<const fs::path> temporary_png(const cv::Mat& image) {
  const fs::path path =
      fs::temp_directory_path() / ("vqgrasp_bench_" + std::to_string(getpid()) + ".png");
  io::write_png(path, image);
  return std::shared_ptr<const fs::path>(new fs::path(path), [](const fs::path* p) {
    std::error_code ignored;
    fs::remove(*p, ignored);
    delete p;
  });
}

// One step of the workload, ready to be called repeatedly.
std::function<void()> make_step(const Settings& s, int batch) {
  Generator gen(1);
  auto model = models::make_model(s.model, "{}", 1);
  if (auto* cascade = dynamic_cast<models::Cascade*>(model.get())) cascade->freeze_representation();
  if (s.workload == "detect" || s.workload == "predict") {
    detect::DetectorOptions options;  // the 300-pixel window about the image's centre
    options.crop_size = 300;
    options.input_size = s.size;
    const auto detector = std::make_shared<detect::GraspDetector>(
        std::dynamic_pointer_cast<models::GraspModel>(model), options);
    const data::SyntheticScene scene = data::render_synthetic_scene(1, 0);
    const cv::Mat image = scene.image, depth = scene.depth;
    if (s.workload == "detect") return [detector, image, depth] { detector->detect(image, depth); };
    const auto file =
        s.image.empty() ? temporary_png(image) : std::make_shared<const fs::path>(s.image);
    return [detector, file] { detector->detect(tools::read_colour_image(file->string())); };
  }
  const Tensor x =
      Tensor::uniform({batch, model->input_channels(), s.size, s.size}, -0.5f, 0.5f, gen);
  if (s.workload == "inference") {
    model->eval();
    return [model, x] {
      autograd::NoGradGuard no_grad;
      model->forward_outputs(x);
    };
  }
  model->train();
  nn::NamedTensors trainable;
  for (const auto& [name, p] : model->named_parameters())
    if (p.requires_grad()) trainable.emplace_back(name, p);
  auto adam = std::make_shared<optim::Adam>(trainable);
  if (s.model == "vqvae") {
    auto vqvae = std::dynamic_pointer_cast<models::VQVAE>(model);
    return [vqvae, adam, x] {
      adam->zero_grad();
      train::vqvae_loss(vqvae->forward(x), x).total.backward();
      adam->step();
    };
  }
  auto grasp = std::dynamic_pointer_cast<models::GraspModel>(model);
  // The targets take the maps' shape: GGCNN's strided geometry returns 300 for 300 but not
  // every size for itself.
  Shape maps_shape;
  {
    autograd::NoGradGuard no_grad;
    maps_shape = grasp->forward(x).quality.shape();
  }
  grasp::NetworkMaps<Tensor> targets;
  for (Tensor* t : {&targets.quality, &targets.cos2, &targets.sin2, &targets.width})
    *t = Tensor::uniform(maps_shape, 0.0f, 1.0f, gen);
  return [grasp, adam, x, targets] {
    adam->zero_grad();
    train::grasp_loss(grasp->forward(x), targets).total.backward();
    adam->step();
  };
}

// Measures one workload in this process.
Json measure(const Settings& s, double matmul, double peak) {
  const int batch = s.workload == "detect" || s.workload == "predict" ? 1
                    : s.batch > 0                                     ? s.batch
                                  : (s.workload == "inference" ? 1 : 8);
  const auto step = make_step(s, batch);
  profiler::reset();
  profiler::enable();
  step();  // counts the work and warms up
  profiler::enable(false);
  const double flops = profiler::total_flops();
  std::vector<double> runs;
  for (int r = 0; r < s.repetitions; ++r) {
    const auto start = Clock::now();
    step();
    runs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count() / batch);
  }
  std::vector<double> sorted = runs;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  // Nearest rank: the smallest run that at least 90 % of the runs do not exceed.
  const double p90 = sorted[static_cast<std::size_t>(std::ceil(0.9 * sorted.size())) - 1];
  const double gflop_per_image = flops / batch * 1e-9;
  const double gflops = gflop_per_image / (median / 1000.0);
  if (s.profile) {
    profiler::reset();
    profiler::enable();
    step();
    profiler::enable(false);
    std::cerr << "profile of one " << s.model << " " << s.workload << " (batch " << batch << "):\n"
              << profiler::table() << "\n";
    if (!profiler::part_snapshot().empty())
      std::cerr << "by part of the network:\n" << profiler::parts_table() << "\n";
  }
  const StorageStatistics storage = storage_statistics();
  return {{"model", s.model},
          {"workload", s.workload},
          {"batch", batch},
          {"ms_per_image", median},
          {"ms_per_image_min", sorted.front()},
          {"ms_per_image_runs", runs},
          {"p50_ms", median},
          {"p90_ms", p90},
          {"gflop_per_image", gflop_per_image},
          {"gflops", gflops},
          {"fraction_of_matmul", gflops / matmul},
          {"matmul_gflops", matmul},
          {"fraction_of_peak", gflops / peak},
          {"peak_rss_mib", peak_rss_mib()},
          {"peak_tensor_mib", storage.peak_live_bytes / 1048576.0},
          {"peak_tensor_and_cache_mib", storage.peak_held_bytes / 1048576.0}};
}

// Runs this executable again for one workload and returns its JSON result.
Json run_child(const Settings& s, const std::string& model, const std::string& workload) {
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw Error("vqgrasp_bench: cannot find its own executable");
  exe[n] = '\0';
  std::string command = std::string(exe) + " --json --model " + model + " --workload " + workload +
                        " --size " + std::to_string(s.size) + " --repetitions " +
                        std::to_string(s.repetitions) + " --threads " +
                        std::to_string(num_threads());
  if (s.batch > 0) command += " --batch " + std::to_string(s.batch);
  if (s.profile) command += " --profile";
  if (!s.image.empty()) command += " --image '" + s.image + "'";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw Error("vqgrasp_bench: cannot start " + command);
  std::string out;
  char buffer[4096];
  while (std::size_t got = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, got);
  const int status = pclose(pipe);
  if (status != 0) throw Error("vqgrasp_bench: child for " + model + " " + workload + " failed");
  return Json::parse(out).at("results").at(0);
}

void print_table(const Json& report) {
  const Json& peak = report["peak"];
  std::printf(
      "%s, %s build: FMA peak %.1f GFLOP/s a thread, measured (nominal from /proc/cpuinfo's "
      "%.0f MHz: %.1f); %d threads: peak %.1f GFLOP/s\n",
      peak["cpu"].get<std::string>().c_str(), peak["vector_isa"].get<std::string>().c_str(),
      peak["fma_gflops_per_thread"].get<double>(), peak["reported_mhz"].get<double>(),
      peak["nominal_gflops_per_thread"].get<double>(), report["threads"].get<int>(),
      peak["gflops"].get<double>());
  std::printf(
      "matmul (2048^3, %d threads): %.1f GFLOP/s; \"of matmul\" is of the rate measured "
      "just before each workload (the matmul column)\n",
      report["threads"].get<int>(), report["matmul_gflops"].get<double>());
  std::printf("%-10s %-11s %5s %10s %10s %10s %9s %9s %9s %8s %10s\n", "model", "workload", "batch",
              "p50 ms/im", "p90 ms/im", "min ms/im", "GFLOP/s", "matmul", "of matmul", "of peak",
              "peak MiB");
  for (const Json& r : report["results"])
    std::printf("%-10s %-11s %5d %10.2f %10.2f %10.2f %9.1f %9.1f %8.0f%% %7.0f%% %10.0f\n",
                r["model"].get<std::string>().c_str(), r["workload"].get<std::string>().c_str(),
                r["batch"].get<int>(), r["p50_ms"].get<double>(), r["p90_ms"].get<double>(),
                r["ms_per_image_min"].get<double>(), r["gflops"].get<double>(),
                r["matmul_gflops"].get<double>(), 100 * r["fraction_of_matmul"].get<double>(),
                100 * r["fraction_of_peak"].get<double>(), r["peak_rss_mib"].get<double>());
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Time inference and training steps of the vqgrasp models", "vqgrasp_bench"};
  Settings s;
  app.add_option("--model", s.model, "one model (default: all)")->check(CLI::IsMember(kModels));
  app.add_option("--workload", s.workload, "one workload (default: all)")
      ->check(CLI::IsMember(kWorkloads));
  app.add_option(
         "--batch", s.batch,
         "batch size (default: 1 for inference, 8 for training; detection and prediction are "
         "one image)")
      ->check(CLI::PositiveNumber);
  app.add_option("--size", s.size, "input height and width")->check(CLI::Range(32, 2048));
  app.add_option("--repetitions", s.repetitions, "timed runs per workload")
      ->check(CLI::Range(1, 10000));
  app.add_option("--image", s.image,
                 "predict's image, read from disk every call (default: the synthetic 640x480 "
                 "scene of detect, written to a temporary PNG)")
      ->check(CLI::ExistingFile);
  app.add_flag("--profile", s.profile, "print a per-op time profile of one step to stderr");
  app.add_flag("--json", s.json, "one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    const double matmul = matmul_gflops();
    const bench::CpuPeak cpu = bench::measure_cpu_peak();
    const double peak = cpu.fma_gflops * num_threads();
    Json report = {{"matmul_gflops", matmul},
                   {"threads", num_threads()},
                   {"peak",
                    {{"cpu", cpu.model},
                     {"vector_isa", cpu.vector_isa},
                     {"reported_mhz", cpu.reported_mhz},
                     {"fma_gflops_per_thread", cpu.fma_gflops},
                     {"nominal_gflops_per_thread", cpu.nominal_gflops},
                     {"gflops", peak}}},
                   {"results", Json::array()}};
    if (!s.model.empty() && !s.workload.empty()) {
      if (!has_workload(s.model, s.workload))
        throw UsageError("the " + s.model + " has no " + s.workload + " workload");
      report["results"].push_back(measure(s, matmul, peak));
    } else {
      for (const std::string& model : kModels)
        for (const std::string& workload : kWorkloads) {
          if ((!s.model.empty() && model != s.model) ||
              (!s.workload.empty() && workload != s.workload) || !has_workload(model, workload))
            continue;
          std::cerr << "vqgrasp_bench: " << model << " " << workload << "\n";
          Json result = run_child(s, model, workload);
          // The peak measured here, once, for every child's share.
          result["fraction_of_peak"] = result["gflops"].get<double>() / peak;
          report["results"].push_back(result);
        }
    }
    if (s.json)
      std::cout << report.dump() << "\n";
    else
      print_table(report);
    return 0;
  });
}
