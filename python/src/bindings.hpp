// The parts of the module, each bound by its own file (module.cpp calls them in order).
#pragma once

#include <pybind11/pybind11.h>

namespace vqgrasp::python {

namespace py = pybind11;

void bind_errors(py::module_& m);     // errors.cpp: library errors as Python exceptions
void bind_detection(py::module_& m);  // detection.cpp: load, Model, Grasp, Detection, files
void bind_datasets(py::module_& m);   // datasets.cpp: datasets, samples, evaluate
void bind_training(py::module_& m);   // training.cpp: train
void bind_robot(py::module_& m);      // robot.cpp: Baxter, plan_grasp

}  // namespace vqgrasp::python
