// dropd.ate: the evaluator of `dropd eval` (eval/ate.h) on numpy arrays or TUM files.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "dropd/eval/ate.h"
#include "dropd/eval/trajectory_alignment.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/python/bindings.h"
#include "dropd/python/numpy_arrays.h"

namespace dropd::python {
namespace py = pybind11;
namespace {

io::Trajectory TrajectoryArgument(const py::object& value, const std::string& name) {
  if (py::isinstance<py::str>(value)) return io::ReadTumTrajectory(value.cast<std::string>());
  if (!py::isinstance<py::array>(value) && !py::isinstance<py::list>(value)) {
    throw py::type_error(name + ": expected a TUM trajectory file or an (N, 8) array");
  }
  return TrajectoryFromArray(py::array::ensure(value), name);
}

py::dict Ate(const py::object& gt, const py::object& est, const std::string& align,
             double max_difference, double offset) {
  eval::AteOptions options;
  options.align = eval::ParseAlignment(align, "align");
  options.max_difference = max_difference;
  options.offset = offset;
  const io::Trajectory gt_poses = TrajectoryArgument(gt, "gt");
  const io::Trajectory est_poses = TrajectoryArgument(est, "est");
  eval::AteResult r;
  {
    py::gil_scoped_release release;
    r = eval::ComputeAte(gt_poses, est_poses, options);
  }
  py::dict out;
  out["rmse"] = r.rmse;
  out["mean"] = r.mean;
  out["median"] = r.median;
  out["std"] = r.std;
  out["min"] = r.min;
  out["max"] = r.max;
  out["pairs"] = r.pairs;
  out["scale"] = r.scale;
  out["align"] = eval::AlignmentName(options.align);
  return out;
}

}  // namespace

void RegisterEval(py::module_& m) {
  m.def("ate", &Ate, py::arg("gt"), py::arg("est"), py::arg("align") = "sim3",
        py::arg("max_difference") = 0.02, py::arg("offset") = 0.0,
        R"(Absolute trajectory error, as `dropd eval` (TUM evaluate_ate.py / evo_ape).

gt, est: TUM trajectory files or (N, 8) arrays (timestamp tx ty tz qx qy qz qw); align: "none",
"se3" or "sim3". Returns a dict with rmse, mean, median, std, min, max (metres), pairs, scale.)");
  m.def(
      "read_trajectory",
      [](const std::string& path) { return TrajectoryArray(io::ReadTumTrajectory(path)); },
      py::arg("path"), "A TUM trajectory file as an (N, 8) array.");
}

}  // namespace dropd::python
