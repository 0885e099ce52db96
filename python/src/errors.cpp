// The library's errors as the Python exceptions a user expects, with the library's messages:
// FileError (and the standard library's filesystem errors) as OSError, ValueError, ShapeError and
// UsageError as ValueError, any other vqgrasp::Error as RuntimeError.
#include <filesystem>

#include "bindings.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::python {

void bind_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const FileError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const ValueError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const ShapeError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

}  // namespace vqgrasp::python
