// The compiled part of the `kinecal` Python package (kinecal._kinecal); python/kinecal/__init__.py
// re-exports it. docs/python.md documents the API.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "convert.h"

PYBIND11_MODULE(_kinecal, m) {
  m.doc() = "kinecal: base-frame calibration of coupled robots (compiled part; import kinecal)";
  m.attr("__version__") = KINECAL_VERSION;
  kinecal::python::RegisterExceptionTranslation();
  kinecal::python::BindCore(m);
#ifdef KINECAL_PYTHON_HAVE_SIM
  kinecal::python::BindSim(m);
  m.attr("has_simulator") = true;
#else
  m.attr("has_simulator") = false;
#endif
}
