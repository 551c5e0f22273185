// The generated kernels over arrays: each argument one sample, shape (k,), or
// N samples, shape (N, k); parameters one set for all samples or one per
// sample. The loop runs without the GIL, from 4 samples on through the
// kernel's batch form (structure of arrays, the per-sample kernel's bits). Refused with InputError: a wrong
// shape, a value that is not finite, or a sample outside the kernels' domain
// (an output that is not finite), so no NaN reaches the caller.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <bipedgen/generated/biped_kernels.h>
#include <bipedgen/model/input_error.h>
#include "python/src/bindings.h"

namespace py = pybind11;

namespace bipedgen::python {
namespace {

using In = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows per batch call: a block's structure-of-arrays copies (at most 51
// inputs and 320 outputs a row, 0.74 MB) stay in cache; not 256, whose
// power-of-two stride puts a block's rows in the same cache sets
// (docs/benchmarks.md).
constexpr py::ssize_t kBlock = 250;

// An argument as rows of width k: its row count (0 for a single sample).
struct Arg {
  const double* data = nullptr;
  py::ssize_t rows = 0;  // 0: one row, broadcast
  bool batch = false;
};

Arg Check(const std::string& kernel, const char* name, const In& a, int k) {
  const bool ok = (a.ndim() == 1 && a.shape(0) == k) || (a.ndim() == 2 && a.shape(1) == k);
  if (!ok) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += fmt::format("{}{}", i ? ", " : "", a.shape(i));
    throw InputError({.what = "wrong array shape",
                      .where = fmt::format("bipedgen.kernels.{}({})", kernel, name),
                      .expected = fmt::format("shape ({},) or (N, {}) of float64", k, k),
                      .got = got + (a.ndim() == 1 ? ",)" : ")"),
                      .hint = "one sample per row, laid out as generated/<kernel>.h documents"});
  }
  return {a.data(), a.ndim() == 2 ? a.shape(0) : 1, a.ndim() == 2};
}

void CheckFinite(const std::string& kernel, const char* name, const Arg& a, int k) {
  const py::ssize_t n = a.rows * k;
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(a.data[i]))
      throw InputError({.what = "a value that is not finite",
                        .where = fmt::format("bipedgen.kernels.{}({})[{}, {}]", kernel, name, i / k, i % k),
                        .expected = "finite numbers",
                        .got = fmt::format("{}", a.data[i]),
                        .hint = "the kernels are defined on finite inputs only"});
}

// Evaluates fn(row pointers..., out) over the rows: every batch argument has
// the same row count N; the others are used for every row.
void CheckOutputs(const std::string& kernel, const double* out, py::ssize_t rows, int outputs,
                  const std::vector<std::string>& out_names) {
  for (py::ssize_t i = 0; i < rows * outputs; ++i)
    if (!std::isfinite(out[i]))
      throw InputError({.what = "a sample outside the kernels' valid domain",
                        .where = fmt::format("bipedgen.kernels.{}: sample {}", kernel, i / outputs),
                        .expected = "a vertical load zdd_CG - g_Z >= 0.2 |g_Z|, the feet at least 2 cm apart in y and "
                                    "positive masses (generated/<kernel>.manifest.json)",
                        .got = fmt::format("{} = {}", out_names[i % outputs], out[i]),
                        .hint = "check params (kernels.parameter_names) and the sample's accelerations"});
}

// fn(row pointers..., out) evaluates one sample; batch(n, column pointers...,
// out) n samples in structure of arrays (the kernel's NameBatch, each
// sample's result fn's bit for bit), used from 4 samples on, kBlock at a time.
template <typename Fn, typename BatchFn>
py::array Evaluate(const std::string& kernel, int outputs, const std::vector<std::string>& out_names,
                   const std::vector<const char*>& names,
                   const std::vector<In>& arrays, const std::vector<int>& widths, Fn fn, BatchFn batch_fn) {
  std::vector<Arg> args;
  py::ssize_t n = -1;
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    args.push_back(Check(kernel, names[i], arrays[i], widths[i]));
    if (!args.back().batch) continue;
    if (n >= 0 && args.back().rows != n)
      throw InputError({.what = "arrays with different sample counts",
                        .where = fmt::format("bipedgen.kernels.{}({})", kernel, names[i]),
                        .expected = fmt::format("{} rows, as the arrays before it", n),
                        .got = fmt::format("{} rows", args.back().rows),
                        .hint = "one row per sample in every (N, k) argument"});
    n = args.back().rows;
  }
  const bool batch = n >= 0;
  const py::ssize_t rows = batch ? n : 1;
  py::array_t<double> out = batch ? py::array_t<double>({rows, py::ssize_t(outputs)}) : py::array_t<double>(outputs);
  double* o = out.mutable_data();
  {
    py::gil_scoped_release free;
    for (std::size_t i = 0; i < args.size(); ++i) CheckFinite(kernel, names[i], args[i], widths[i]);
    if (rows >= 4) {
      // Blocks of kBlock rows, element e of block row r at [e * count + r]
      // (the broadcast arguments repeated): the transposes and the batch's
      // rows stay in cache at any N.
      std::vector<std::vector<double>> soa(args.size());
      std::vector<const double*> cols(args.size());
      for (std::size_t i = 0; i < args.size(); ++i) soa[i].resize(static_cast<std::size_t>(widths[i] * kBlock));
      std::vector<double> t(static_cast<std::size_t>(outputs * kBlock));
      for (py::ssize_t first = 0; first < rows; first += kBlock) {
        const py::ssize_t count = std::min<py::ssize_t>(kBlock, rows - first);
        for (std::size_t i = 0; i < args.size(); ++i) {
          for (py::ssize_t r = 0; r < count; ++r) {
            const double* src = args[i].data + (args[i].batch ? (first + r) * widths[i] : 0);
            for (int e = 0; e < widths[i]; ++e) soa[i][static_cast<std::size_t>(e * count + r)] = src[e];
          }
          cols[i] = soa[i].data();
        }
        batch_fn(static_cast<int>(count), cols.data(), t.data());
        for (py::ssize_t r = 0; r < count; ++r)
          for (int e = 0; e < outputs; ++e) o[(first + r) * outputs + e] = t[static_cast<std::size_t>(e * count + r)];
      }
    } else {
      std::vector<const double*> row(args.size());
      for (py::ssize_t r = 0; r < rows; ++r) {
        for (std::size_t i = 0; i < args.size(); ++i) row[i] = args[i].data + (args[i].batch ? r * widths[i] : 0);
        fn(row.data(), o + r * outputs);
      }
    }
    CheckOutputs(kernel, o, rows, outputs, out_names);
  }
  return out;
}

py::array Defaults() {
  return py::array_t<double>(kernels::kNumParameters, kernels::kDefaultParameters);
}

template <typename Dims, auto Kernel, auto Batch>
void BindMotion(py::module_& k, const char* name, const char* const* out_names, py::dict& outputs) {
  const std::vector<std::string> outs(out_names, out_names + Dims::kOut);
  k.def(
      name,
      [name, outs](const In& q, const In& qd, const In& qdd, py::object params) {
        const In p = params.is_none() ? In(Defaults()) : params.cast<In>();
        return Evaluate(name, Dims::kOut, outs, {"q", "qd", "qdd", "params"}, {q, qd, qdd, p},
                        {Dims::kQ, Dims::kQd, Dims::kQdd, Dims::kParams},
                        [](const double* const* a, double* out) { Kernel(a[0], a[1], a[2], a[3], out); },
                        [](int n, const double* const* a, double* out) { Batch(n, a[0], a[1], a[2], a[3], out); });
      },
      py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("params") = py::none());
  outputs[name] = outs;
}

template <typename Dims, auto Kernel, auto Batch>
void BindPose(py::module_& k, const char* name, const char* const* out_names, py::dict& outputs) {
  const std::vector<std::string> outs(out_names, out_names + Dims::kOut);
  k.def(
      name,
      [name, outs](const In& q, py::object params) {
        const In p = params.is_none() ? In(Defaults()) : params.cast<In>();
        return Evaluate(name, Dims::kOut, outs, {"q", "params"}, {q, p}, {Dims::kQ, Dims::kParams},
                        [](const double* const* a, double* out) { Kernel(a[0], a[1], out); },
                        [](int n, const double* const* a, double* out) { Batch(n, a[0], a[1], out); });
      },
      py::arg("q"), py::arg("params") = py::none());
  outputs[name] = outs;
}

template <typename Dims, auto Kernel, auto Batch>
void BindWithReactions(py::module_& k, const char* name, const char* const* out_names, py::dict& outputs) {
  const std::vector<std::string> outs(out_names, out_names + Dims::kOut);
  k.def(
      name,
      [name, outs](const In& q, const In& qd, const In& qdd, const In& reactions, const In& contacts,
                   py::object params) {
        const In p = params.is_none() ? In(Defaults()) : params.cast<In>();
        return Evaluate(name, Dims::kOut, outs, {"q", "qd", "qdd", "reactions", "contacts", "params"},
                        {q, qd, qdd, reactions, contacts, p},
                        {Dims::kQ, Dims::kQd, Dims::kQdd, Dims::kReactions, Dims::kContacts, Dims::kParams},
                        [](const double* const* a, double* out) { Kernel(a[0], a[1], a[2], a[5], a[3], a[4], out); },
                        [](int n, const double* const* a, double* out) {
                          Batch(n, a[0], a[1], a[2], a[5], a[3], a[4], out);
                        });
      },
      py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("reactions"), py::arg("contacts"),
      py::arg("params") = py::none());
  outputs[name] = outs;
}

}  // namespace

void BindKernels(py::module_& m) {
  namespace K = bipedgen::kernels;
  py::module_ k = m.def_submodule("kernels", "The generated kernels (generated/*.h) over arrays of samples.");
  py::dict outputs;
  BindMotion<K::BalanceLeftDims, &K::BalanceLeft, &K::BalanceLeftBatch>(k, "balance_left", K::kBalanceLeftOutputNames,
                                                                        outputs);
  BindMotion<K::BalanceRightDims, &K::BalanceRight, &K::BalanceRightBatch>(k, "balance_right",
                                                                           K::kBalanceRightOutputNames, outputs);
  BindMotion<K::ZmpSensitivityLeftDims, &K::ZmpSensitivityLeft, &K::ZmpSensitivityLeftBatch>(
      k, "zmp_sensitivity_left", K::kZmpSensitivityLeftOutputNames, outputs);
  BindMotion<K::ZmpSensitivityRightDims, &K::ZmpSensitivityRight, &K::ZmpSensitivityRightBatch>(
      k, "zmp_sensitivity_right", K::kZmpSensitivityRightOutputNames, outputs);
  BindWithReactions<K::NewtonEulerLeftDims, &K::NewtonEulerLeft, &K::NewtonEulerLeftBatch>(
      k, "newton_euler_left", K::kNewtonEulerLeftOutputNames, outputs);
  BindWithReactions<K::NewtonEulerRightDims, &K::NewtonEulerRight, &K::NewtonEulerRightBatch>(
      k, "newton_euler_right", K::kNewtonEulerRightOutputNames, outputs);
  BindWithReactions<K::JointTorquesLeftDims, &K::JointTorquesLeft, &K::JointTorquesLeftBatch>(
      k, "joint_torques_left", K::kJointTorquesLeftOutputNames, outputs);
  BindWithReactions<K::JointTorquesRightDims, &K::JointTorquesRight, &K::JointTorquesRightBatch>(
      k, "joint_torques_right", K::kJointTorquesRightOutputNames, outputs);
  BindPose<K::SkeletonDims, &K::Skeleton, &K::SkeletonBatch>(k, "skeleton", K::kSkeletonOutputNames, outputs);
  BindPose<K::LegKinematicsDims, &K::LegKinematics, &K::LegKinematicsBatch>(k, "leg_kinematics",
                                                                            K::kLegKinematicsOutputNames, outputs);
  k.attr("output_names") = outputs;
  k.attr("parameter_names") = std::vector<std::string>(K::kParameterNames, K::kParameterNames + K::kNumParameters);
  k.attr("default_parameters") = Defaults();
}

}  // namespace bipedgen::python
