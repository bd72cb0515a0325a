#include "common/space.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "common/message_text.h"

namespace gymrpc {
namespace {

bool AllEqual(const std::vector<double>& v) {
  return std::adjacent_find(v.begin(), v.end(), std::not_equal_to<>()) == v.end();
}

std::string BoundString(const std::vector<double>& bound) {
  if (!bound.empty() && AllEqual(bound)) return absl::StrCat(bound[0]);
  return absl::StrCat("[", absl::StrJoin(bound, " "), "]");
}

absl::Status CheckShape(const Tensor& x, const std::vector<int64_t>& shape, absl::string_view what,
                        const Space& space) {
  if (x.shape() == shape) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(what, " has shape ", ShapeString(x.shape()),
                                                 ", but ", space.ToString(), " needs shape ",
                                                 ShapeString(shape)));
}

}  // namespace

Space Space::Discrete(int64_t n, int64_t start) {
  Space s;
  s.kind_ = Kind::kDiscrete;
  s.n_ = n;
  s.start_ = start;
  s.dtype_ = DType::kInt64;
  return s;
}

Space Space::Box(std::vector<double> low, std::vector<double> high, std::vector<int64_t> shape,
                 DType dtype) {
  Space s;
  s.kind_ = Kind::kBox;
  s.dtype_ = dtype;
  if (dtype == DType::kFloat32) {
    for (double& b : low) b = static_cast<float>(b);
    for (double& b : high) b = static_cast<float>(b);
  }
  s.low_ = std::move(low);
  s.high_ = std::move(high);
  s.shape_ = std::move(shape);
  return s;
}

Space Space::Box(double low, double high, std::vector<int64_t> shape, DType dtype) {
  const auto n = static_cast<size_t>(NumElements(shape));
  return Box(std::vector<double>(n, low), std::vector<double>(n, high), std::move(shape), dtype);
}

Space Space::MultiDiscrete(std::vector<int64_t> nvec, std::vector<int64_t> start) {
  Space s;
  s.kind_ = Kind::kMultiDiscrete;
  s.dtype_ = DType::kInt64;
  s.shape_ = {static_cast<int64_t>(nvec.size())};
  if (start.empty()) start.assign(nvec.size(), 0);
  s.nvec_ = std::move(nvec);
  s.starts_ = std::move(start);
  return s;
}

absl::Status Space::Validate(const Tensor& x, absl::string_view what) const {
  switch (kind_) {
    case Kind::kDiscrete: {
      if (!IsIntegerDType(x.dtype())) {
        return absl::InvalidArgumentError(absl::StrCat(what, " has dtype ", DTypeName(x.dtype()),
                                                       ", but ", ToString(),
                                                       " needs an integer scalar"));
      }
      if (!x.shape().empty()) {
        return absl::InvalidArgumentError(absl::StrCat(what, " has shape ", ShapeString(x.shape()),
                                                       ", but ", ToString(),
                                                       " needs a scalar (shape ())"));
      }
      const int64_t v = x.AsInt64(0);
      if (v < start_ || v >= start_ + n_) {
        return absl::InvalidArgumentError(absl::StrCat(what, " ", v, " is outside ", ToString(),
                                                       ": expected an integer in [", start_, ", ",
                                                       start_ + n_ - 1, "]"));
      }
      return absl::OkStatus();
    }
    case Kind::kMultiDiscrete: {
      if (!IsIntegerDType(x.dtype())) {
        return absl::InvalidArgumentError(absl::StrCat(what, " has dtype ", DTypeName(x.dtype()),
                                                       ", but ", ToString(), " needs integers"));
      }
      if (absl::Status s = CheckShape(x, shape_, what, *this); !s.ok()) return s;
      for (int64_t i = 0; i < x.size(); ++i) {
        const int64_t v = x.AsInt64(i);
        if (v < starts_[i] || v >= starts_[i] + nvec_[i]) {
          return absl::InvalidArgumentError(absl::StrCat(
              what, "[", i, "] = ", v, " is outside ", ToString(), ": expected an integer in [",
              starts_[i], ", ", starts_[i] + nvec_[i] - 1, "]"));
        }
      }
      return absl::OkStatus();
    }
    case Kind::kBox: {
      if (!IsFloatDType(x.dtype())) {
        return absl::InvalidArgumentError(absl::StrCat(what, " has dtype ", DTypeName(x.dtype()),
                                                       ", but ", ToString(),
                                                       " needs float32 or float64 values"));
      }
      if (absl::Status s = CheckShape(x, shape_, what, *this); !s.ok()) return s;
      for (int64_t i = 0; i < x.size(); ++i) {
        const double v = x.AsDouble(i);
        if (!std::isfinite(v)) {
          return absl::InvalidArgumentError(absl::StrCat(what, "[", i, "] is ",
                                                         std::isnan(v) ? "NaN" : "infinite",
                                                         "; values must be finite numbers"));
        }
        if (v < low_[i] || v > high_[i]) {
          // Exact, not StrCat's 6 digits: 1 + 1e-9 would read "1 is outside [-1, 1]".
          return absl::InvalidArgumentError(absl::StrCat(
              what, "[", i, "] = ", ExactNumber(v), " is outside ", ToString(),
              ": expected a value in [", ExactNumber(low_[i]), ", ", ExactNumber(high_[i]), "]"));
        }
      }
      return absl::OkStatus();
    }
  }
  return absl::InternalError("unknown space kind");
}

Tensor Space::Sample(Rng& rng) const {
  switch (kind_) {
    case Kind::kDiscrete:
      return Tensor::Scalar(start_ + rng.Integers(0, n_));
    case Kind::kMultiDiscrete: {
      std::vector<int64_t> v(nvec_.size());
      for (size_t i = 0; i < v.size(); ++i) v[i] = starts_[i] + rng.Integers(0, nvec_[i]);
      return Tensor::Vector(std::move(v));
    }
    case Kind::kBox:
      break;
  }
  std::vector<double> v(low_.size());
  for (size_t i = 0; i < v.size(); ++i) {
    const bool bounded_below = std::isfinite(low_[i]);
    const bool bounded_above = std::isfinite(high_[i]);
    if (bounded_below && bounded_above) {
      v[i] = rng.Uniform(low_[i], high_[i]);
    } else if (bounded_below) {
      v[i] = low_[i] + rng.Exponential();
    } else if (bounded_above) {
      v[i] = high_[i] - rng.Exponential();
    } else {
      v[i] = rng.Normal();
    }
  }
  if (dtype_ == DType::kFloat32) {
    // Rounding to float may land just past a bound; clamp so the sample stays inside.
    std::vector<float> f(v.size());
    for (size_t i = 0; i < v.size(); ++i) {
      f[i] = std::clamp(static_cast<float>(v[i]), static_cast<float>(low_[i]),
                        static_cast<float>(high_[i]));
    }
    return Tensor(DType::kFloat32, shape_, std::move(f));
  }
  return Tensor(DType::kFloat64, shape_, std::move(v));
}

std::string Space::ToString() const {
  switch (kind_) {
    case Kind::kDiscrete:
      if (start_ == 0) return absl::StrCat("Discrete(", n_, ")");
      return absl::StrCat("Discrete(", n_, ", start=", start_, ")");
    case Kind::kMultiDiscrete:
      return absl::StrCat("MultiDiscrete([", absl::StrJoin(nvec_, " "), "])");
    case Kind::kBox:
      return absl::StrCat("Box(", BoundString(low_), ", ", BoundString(high_), ", ",
                          ShapeString(shape_), ", ", DTypeName(dtype_), ")");
  }
  return "unknown space";
}

absl::StatusOr<Space> BatchSpace(const Space& space, int64_t n) {
  if (n < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot batch ", n, " elements of ", space.ToString(), ": need n >= 1"));
  }
  const auto count = static_cast<size_t>(n);
  switch (space.kind()) {
    case Space::Kind::kDiscrete:
      return Space::MultiDiscrete(std::vector<int64_t>(count, space.n()),
                                  std::vector<int64_t>(count, space.start()));
    case Space::Kind::kBox: {
      std::vector<double> low;
      std::vector<double> high;
      low.reserve(count * space.low().size());
      high.reserve(count * space.high().size());
      for (size_t i = 0; i < count; ++i) {
        low.insert(low.end(), space.low().begin(), space.low().end());
        high.insert(high.end(), space.high().begin(), space.high().end());
      }
      std::vector<int64_t> shape = {n};
      shape.insert(shape.end(), space.shape().begin(), space.shape().end());
      return Space::Box(std::move(low), std::move(high), std::move(shape), space.dtype());
    }
    case Space::Kind::kMultiDiscrete:
      break;
  }
  return absl::UnimplementedError(absl::StrCat(
      "cannot batch ", space.ToString(),
      ": Gymnasium batches a MultiDiscrete into an integer Box, which gymrpc does not have"));
}

bool operator==(const Space& a, const Space& b) {
  return a.kind_ == b.kind_ && a.n_ == b.n_ && a.start_ == b.start_ && a.low_ == b.low_ &&
         a.high_ == b.high_ && a.shape_ == b.shape_ && a.dtype_ == b.dtype_ && a.nvec_ == b.nvec_ &&
         a.starts_ == b.starts_;
}

}  // namespace gymrpc
