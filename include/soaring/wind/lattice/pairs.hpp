#pragma once
// LatticePairs (docs/wind.md): the lattice of real fields taken two at a
// time as one complex transform, in single precision, one x-plane at a time.

#include <fftw3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/wind/lattice/fftw.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring {

namespace detail {

// Plans of LatticePairs (float; cached and owned as every plan, fftw.hpp),
// for an N-mode field on M points; spectra in FFT order along every axis
// (N slots each, the slot of -N/2 empty):
//   x: out-of-place backward c2c along x of the N^2 lines of an
//      [x (M)][ky (N)][kz (N)] buffer (x stride x_pass_stride(N^2)) into one
//      of the same shape;
//   y: out-of-place backward c2c along y of N / 2 columns of a
//      [y (M)][kz (N)] plane into N / 2 columns of an [y (M)][z (M)] plane,
//      run twice: columns kz >= 0 to z = kz, kz < 0 to z = M + kz (the
//      other columns stay zero from construction on);
//   z: out-of-place backward c2c along z of that plane's M rows.
struct PairPlans {
  std::shared_ptr<const FftwfPlan> x, y, z;
};

inline std::shared_ptr<const PairPlans> pair_plans(int m, int n) {
  return cached_plan<PairPlans>(std::pair<int, int>{m, n}, [&]() -> std::shared_ptr<const PairPlans> {
    const std::size_t lines = static_cast<std::size_t>(n) * n, xs = x_pass_stride(lines);
    const std::size_t mm = static_cast<std::size_t>(m) * m;
    auto xin = fftw_floats(2 * m * xs), xout = fftw_floats(2 * m * xs);
    auto yin = fftw_floats(2 * static_cast<std::size_t>(m) * n);
    auto work = fftw_floats(2 * mm), out = fftw_floats(2 * mm);
    const auto cplx = [](const FftwFloatBuffer& b) { return reinterpret_cast<fftwf_complex*>(b.get()); };
    auto plans = std::make_shared<PairPlans>();
    const auto adopt = [](fftwf_plan p) {
      return std::make_shared<const FftwfPlan>(p, FftwPlan::adopt_lock_tag{});
    };
    {
      const int l = static_cast<int>(lines), st = static_cast<int>(xs);
      const fftw_iodim dim{m, st, st};
      const fftw_iodim loop{l, 1, 1};
      plans->x = adopt(fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(xin), cplx(xout), FFTW_BACKWARD,
                                           FFTW_ESTIMATE));
    }
    {
      // The second run starts N / 2 complex floats in: SIMD-aligned like the
      // first only if N / 2 is even.
      const unsigned flags = FFTW_ESTIMATE | (n % 4 == 0 ? 0u : static_cast<unsigned>(FFTW_UNALIGNED));
      const fftw_iodim dim{m, n, m};
      const fftw_iodim loop{n / 2, 1, 1};
      plans->y = adopt(
          fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(yin), cplx(work), FFTW_BACKWARD, flags));
    }
    {
      const fftw_iodim dim{m, 1, 1};
      const fftw_iodim loop{m, m, m};
      plans->z = adopt(fftwf_plan_guru_dft(1, &dim, 1, &loop, cplx(work), cplx(out), FFTW_BACKWARD,
                                           FFTW_ESTIMATE));
    }
    return plans;
  });
}

}  // namespace detail

// The (oversample N)^3 lattice of real fields taken two at a time ("pairs"),
// in single precision, produced one x-plane at a time (as LatticePlanes).
// Each pair is one complex field a + i b whose spectrum is A + i B over the
// whole mode cube, so one complex transform yields two real ones and every
// pass is a c2c (FFTW's fastest kind); the three 1-D passes skip the zero
// lines of the padded input. For callers that keep the values in float
// anyway (FullInformation): float transforms move half the bytes and fill
// twice the SIMD lanes, and their rounding (measured in
// tests/test_full_information.cpp) stays far below the interpolation error.
//
// Threads: load() of different pairs (each with its own Scratch) and
// plane() calls (each with its own Scratch) may run concurrently; plane()
// after all the load()s it reads. Nothing is allocated after construction
// but by make_scratch().
class LatticePairs {
 public:
  // Per-thread buffers of load() and plane().
  class Scratch {
   public:
    Scratch() = default;

   private:
    friend class LatticePairs;
    Scratch(int m, int n)
        : xin_(detail::fftw_floats(2 * m * detail::x_pass_stride(static_cast<std::size_t>(n) * n))),
          yin_(detail::fftw_floats(2 * static_cast<std::size_t>(m) * n)),
          work_(detail::fftw_floats(2 * static_cast<std::size_t>(m) * m)),
          m_(m),
          n_(n) {}
    // Zero but for the live slots, which every load() rewrites, and the
    // passes never write their inputs: the padding stays zero.
    detail::FftwFloatBuffer xin_, yin_, work_;
    int m_ = 0, n_ = 0;
  };

  // One real field of a pair: component `component` (-1: none, zero) of a
  // field's modes, each times factor[|n|^2] (an empty span: unscaled).
  struct Part {
    int component = -1;
    std::span<const double> factor{};
  };

  LatticePairs() = default;
  // `pairs` pairs of real fields of an N-mode field on (oversample N)^3 points.
  LatticePairs(int n, int oversample, int pairs) : n_(n), pairs_(pairs) {
    detail::require(n >= 4 && n % 2 == 0, "LatticePairs n", n, "an even integer >= 4");
    detail::require(oversample >= 1 && oversample <= 4, "LatticePairs oversample", oversample,
                    "1, 2, 3 or 4");
    detail::require(pairs >= 1, "LatticePairs pairs", pairs, "an integer >= 1");
    m_ = n * oversample;
    xs_ = detail::x_pass_stride(static_cast<std::size_t>(n) * n);
    spectra_.reserve(static_cast<std::size_t>(pairs));
    for (int i = 0; i < pairs; ++i) spectra_.push_back(detail::fftw_floats(2 * m_ * xs_));
    zeros_.assign(ModeLattice(n).size(), 0.0);
    plans_ = detail::pair_plans(m_, n_);
  }

  [[nodiscard]] int grid_size() const noexcept { return m_; }
  [[nodiscard]] int pairs() const noexcept { return pairs_; }
  // Bytes held (the pairs' spectra after the x-pass).
  [[nodiscard]] std::size_t bytes() const noexcept {
    return spectra_.size() * 2 * m_ * xs_ * sizeof(float);
  }
  [[nodiscard]] Scratch make_scratch() const { return Scratch(m_, n_); }

  // Pair `pair` := re + i im, both parts from the wind's modes, transformed
  // along x. The wind is anything with FourierWind's mode accessors
  // (lattice(), n(), real_part(), imag_part(), squared_index()).
  template <class Wind>
  void load(int pair, const Wind& wind, const Part& re, const Part& im, Scratch& scratch) {
    detail::require(pair >= 0 && pair < pairs_, "LatticePairs::load pair", pair,
                    "in [0, pairs())");
    detail::require(re.component >= -1 && re.component < 3 && im.component >= -1 &&
                        im.component < 3,
                    "LatticePairs::load component", std::max(re.component, im.component),
                    "-1 (none), 0, 1 or 2");
    if (wind.n() != n_)
      detail::throw_invalid("LatticePairs::load wind n", wind.n(),
                            "equal to the pairs' n = " + detail::to_text(n_));
    const auto& lat = wind.lattice();
    if (lat.size() > zeros_.size())
      detail::throw_invalid("LatticePairs::load wind.lattice().size()", lat.size(),
                            "<= ModeLattice(n).size()");
    for (const Part* part : {&re, &im})
      if (!part->factor.empty() &&
          part->factor.size() < static_cast<std::size_t>(lat.max_n2()) + 1)
        detail::throw_invalid("LatticePairs::load factor.size()", part->factor.size(),
                              ">= max |n|^2 + 1, or 0");
    if (scratch.m_ != m_ || scratch.n_ != n_) scratch = make_scratch();
    float* in = scratch.xin_.get();
    const int k = lat.kmax(), n = n_;
    const auto slot = [&](int nx, int ny, int nz) {
      return 2 * (detail::fft_slot(nx, m_) * xs_ + detail::fft_slot(ny, n) * n +
                  detail::fft_slot(nz, n));
    };
    const std::uint32_t* n2 = wind.squared_index().data();
    // A missing part reads zeros (a zero factor), an unscaled one unit factors.
    const std::vector<double>& zeros = zeros_;
    struct Source {
      const double *re, *im, *factor;
      bool scaled;
    };
    const auto source = [&](const Part& p) {
      if (p.component < 0) return Source{zeros.data(), zeros.data(), nullptr, false};
      return Source{wind.real_part(p.component).data(), wind.imag_part(p.component).data(),
                    p.factor.empty() ? nullptr : p.factor.data(), !p.factor.empty()};
    };
    const Source sa = source(re), sb = source(im);
    const auto part_of = [&](const Source& p, std::size_t src, double& a, double& b) {
      const double f = p.scaled ? p.factor[n2[src]] : 1.0;
      a = f * p.re[src];
      b = f * p.im[src];
    };
    // Source order (nx fastest). Every mode n of the half lattice gives the
    // slots n and -n: Z(n) = A(n) + i B(n), Z(-n) = conj A(n) + i conj B(n).
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t src = lat.index(nx, ny, nz);
          double ar, ai, br, bi;
          part_of(sa, src, ar, ai);
          part_of(sb, src, br, bi);
          const std::size_t d = slot(nx, ny, nz), e = slot(-nx, -ny, -nz);
          in[d] = static_cast<float>(ar - bi);
          in[d + 1] = static_cast<float>(ai + br);
          in[e] = static_cast<float>(ar + bi);
          in[e + 1] = static_cast<float>(br - ai);
        }
    auto* out = reinterpret_cast<fftwf_complex*>(spectra_[static_cast<std::size_t>(pair)].get());
    fftwf_execute_dft(plans_->x->get(), reinterpret_cast<fftwf_complex*>(in), out);
  }

  // Pair `pair` on the plane x = i h: out[2 (j M + l)] = re and
  // out[2 (j M + l) + 1] = im at (i h, j h, l h). `out` must hold 2 M^2
  // floats and come from fftwf_malloc (SIMD alignment, as the plans').
  void plane(int pair, int i, Scratch& scratch, float* out) const {
    if (scratch.m_ != m_ || scratch.n_ != n_) scratch = make_scratch();
    const auto* src = reinterpret_cast<const fftwf_complex*>(
                          spectra_[static_cast<std::size_t>(pair)].get()) +
                      static_cast<std::size_t>(i) * xs_;
    // FFTW's new-array execute takes non-const inputs; these passes are
    // out-of-place c2c and do not write them.
    auto* plane_in = const_cast<fftwf_complex*>(src);
    auto* yin = reinterpret_cast<fftwf_complex*>(scratch.yin_.get());
    auto* work = reinterpret_cast<fftwf_complex*>(scratch.work_.get());
    const std::size_t half_rows = static_cast<std::size_t>(n_ / 2) * n_;
    if (m_ != n_) {
      // Rows ky = 0 .. N/2 - 1 to y = ky, rows ky = -N/2 .. -1 to y = M + ky.
      std::copy(src[0], src[0] + 2 * half_rows, scratch.yin_.get());
      std::copy(src[half_rows], src[half_rows] + 2 * half_rows,
                scratch.yin_.get() + 2 * static_cast<std::size_t>(m_ - n_ / 2) * n_);
      plane_in = yin;
    }
    fftwf_execute_dft(plans_->y->get(), plane_in, work);
    fftwf_execute_dft(plans_->y->get(), plane_in + n_ / 2, work + (m_ - n_ / 2));
    fftwf_execute_dft(plans_->z->get(), work, reinterpret_cast<fftwf_complex*>(out));
  }

 private:
  int n_ = 0, m_ = 0, pairs_ = 0;
  std::size_t xs_ = 0;
  std::vector<double> zeros_;  // the modes of a missing part
  std::vector<detail::FftwFloatBuffer> spectra_;
  std::shared_ptr<const detail::PairPlans> plans_;
};

}  // namespace soaring
