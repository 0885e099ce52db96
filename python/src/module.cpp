// The extension module vqgrasp._vqgrasp: the library's errors, detection, datasets, training and
// robot bindings, the version and the thread count. python/vqgrasp/__init__.py re-exports it.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/support/version.hpp"

PYBIND11_MODULE(_vqgrasp, m) {
  namespace py = pybind11;
  m.doc() = "vqgrasp's C++ library as a Python extension (use the package vqgrasp).";
  m.attr("__version__") = vqgrasp::kVersion;
  vqgrasp::python::bind_errors(m);
  vqgrasp::python::bind_detection(m);
  vqgrasp::python::bind_datasets(m);
  vqgrasp::python::bind_training(m);
  vqgrasp::python::bind_robot(m);
  m.def("set_threads", &vqgrasp::set_num_threads, py::arg("n"),
        "Sets the worker threads of the library's kernels (0: VQG_THREADS, else every core).");
  m.def("threads", &vqgrasp::num_threads, "The worker threads the library's kernels use.");
  m.def("bf16_available", &vqgrasp::bf16_available,
        "Whether bf16 convolutions run here (oneDNN on a CPU with AVX-512 BF16); elsewhere "
        "train(precision='bf16') says so in one line and trains in fp32.");
}
