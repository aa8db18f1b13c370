// Register-blocked SIMD kernels for dense layers over a chunk of patterns,
// shared by Mlp's gradient pass (core/nn/mlp.h) and EvaluateNetwork
// (core/nn/network.h).
//
// Every buffer is "pattern-major" (one pattern's units contiguous, as
// Eigen's column-major unit x pattern matrices) with its unit dimension
// padded to a whole number of SIMD packets, so each product vectorises over
// units with no remainder and broadcasts the other operand; the padding rows
// hold zeros and add nothing. This avoids Eigen's GEMM packing and
// zero-filling, which cost more than the arithmetic at these thin shapes
// (K = I + 1 or n = a chunk).
//
// Each output coefficient of Panel() is one multiply-add chain over k, in k
// order, in one SIMD lane fixed by its unit: the arithmetic for a pattern
// does not depend on how many patterns a call covers or where the pattern
// sits among them (the pattern blocking only decides which register holds
// the chain). Reduce() sums over patterns, in pattern order.
#ifndef ROBOEMU_CORE_NN_PANEL_KERNELS_H_
#define ROBOEMU_CORE_NN_PANEL_KERNELS_H_

#include <type_traits>

#include "core/base/eigen.h"
#include "core/nn/fast_tanh.h"

namespace roboemu {
namespace panel_internal {

template <typename Scalar>
using Packet = typename Eigen::internal::packet_traits<Scalar>::type;
template <typename Scalar>
constexpr int kPacketSize =
    Eigen::internal::unpacket_traits<Packet<Scalar>>::size;

inline int RoundUp(int n, int multiple) {
  return (n + multiple - 1) / multiple * multiple;
}

// For patterns p in [p0, p0 + PB) and packets v in [v0, v0 + NV) of rows:
//   epi(v, p, sum_{k < kdim} A(packet v, k) * B(k, p)),
// A column-major with leading dimension lda, B with column stride ldb.
template <typename Scalar, int NV, int PB, typename Epilogue>
inline void PanelBlock(const Scalar* a, int lda, int kdim, const Scalar* b,
                       int ldb, int p0, int v0, Epilogue& epi) {
  namespace ei = Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int L = kPacketSize<Scalar>;
  P acc[NV][PB];
  for (int v = 0; v < NV; ++v) {
    for (int q = 0; q < PB; ++q) acc[v][q] = ei::pset1<P>(Scalar(0));
  }
  const Scalar* bp = b + static_cast<Eigen::Index>(p0) * ldb;
  for (int k = 0; k < kdim; ++k) {
    P av[NV];
    for (int v = 0; v < NV; ++v) {
      av[v] =
          ei::ploadu<P>(a + static_cast<Eigen::Index>(k) * lda + (v0 + v) * L);
    }
    for (int q = 0; q < PB; ++q) {
      const P bq = ei::pset1<P>(bp[static_cast<Eigen::Index>(q) * ldb + k]);
      for (int v = 0; v < NV; ++v) acc[v][q] = ei::pmadd(av[v], bq, acc[v][q]);
    }
  }
  for (int q = 0; q < PB; ++q) {
    for (int v = 0; v < NV; ++v) epi(v0 + v, p0 + q, acc[v][q]);
  }
}

template <typename Scalar, int PB, typename Epilogue>
inline void PanelColumns(const Scalar* a, int lda, int kdim, const Scalar* b,
                         int ldb, int p0, int packets, Epilogue& epi) {
  int v = 0;
  for (; v + 3 <= packets; v += 3) {
    PanelBlock<Scalar, 3, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  }
  if (packets - v == 2) {
    PanelBlock<Scalar, 2, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  } else if (packets - v == 1) {
    PanelBlock<Scalar, 1, PB>(a, lda, kdim, b, ldb, p0, v, epi);
  }
}

// Whether the rows run in blocks of 4 packets (4 x 6 = 24 accumulators)
// rather than 3 (3 x 8): for 4 or 8 packets, which 3 leaves a remainder of.
inline bool QuadPackets(int packets) {
  return packets % 4 == 0 && packets % 3 != 0;
}

// epi(v, p, (A B)(packet v, p)) for every packet v < packets of the rows and
// every pattern p < n.
template <typename Scalar, typename Epilogue>
void Panel(const Scalar* a, int lda, int kdim, const Scalar* b, int ldb, int n,
           int packets, Epilogue& epi) {
  if (QuadPackets(packets)) {
    constexpr int kPb = 6;
    int p = 0;
    for (; p + kPb <= n; p += kPb) {
      for (int v = 0; v < packets; v += 4) {
        PanelBlock<Scalar, 4, kPb>(a, lda, kdim, b, ldb, p, v, epi);
      }
    }
    for (; p < n; ++p) {
      for (int v = 0; v < packets; v += 4) {
        PanelBlock<Scalar, 4, 1>(a, lda, kdim, b, ldb, p, v, epi);
      }
    }
    return;
  }
  // 8 patterns x 3 packets = 24 accumulators: fits the 32 AVX-512 registers.
  constexpr int kPb = 8;
  int p = 0;
  for (; p + kPb <= n; p += kPb) {
    PanelColumns<Scalar, kPb>(a, lda, kdim, b, ldb, p, packets, epi);
  }
  for (; p < n; ++p) {
    PanelColumns<Scalar, 1>(a, lda, kdim, b, ldb, p, packets, epi);
  }
}

// out(packet v, c) = sum_{p < n} A(packet v, p) * B(c, p) for packets
// [v0, v0 + NV) and columns [c0, c0 + CB); out has leading dimension ldo.
template <typename Scalar, int NV, int CB>
inline void ReduceBlock(const Scalar* a, int lda, const Scalar* b, int ldb,
                        int n, int v0, int c0, Scalar* out, int ldo) {
  namespace ei = Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int L = kPacketSize<Scalar>;
  P acc[NV][CB];
  for (int v = 0; v < NV; ++v) {
    for (int c = 0; c < CB; ++c) acc[v][c] = ei::pset1<P>(Scalar(0));
  }
  for (int p = 0; p < n; ++p) {
    const Scalar* ap = a + static_cast<Eigen::Index>(p) * lda + v0 * L;
    const Scalar* bp = b + static_cast<Eigen::Index>(p) * ldb + c0;
    P av[NV];
    for (int v = 0; v < NV; ++v) av[v] = ei::ploadu<P>(ap + v * L);
    for (int c = 0; c < CB; ++c) {
      const P bc = ei::pset1<P>(bp[c]);
      for (int v = 0; v < NV; ++v) acc[v][c] = ei::pmadd(av[v], bc, acc[v][c]);
    }
  }
  for (int c = 0; c < CB; ++c) {
    for (int v = 0; v < NV; ++v) {
      ei::pstoreu(out + static_cast<Eigen::Index>(c0 + c) * ldo + (v0 + v) * L,
                  acc[v][c]);
    }
  }
}

// Columns in blocks of CB (NV x CB accumulators), then 4, 2, 1.
template <typename Scalar, int NV, int CB>
inline void ReduceRows(const Scalar* a, int lda, const Scalar* b, int ldb,
                       int n, int v0, int cols, Scalar* out, int ldo) {
  int c = 0;
  for (; c + CB <= cols; c += CB) {
    ReduceBlock<Scalar, NV, CB>(a, lda, b, ldb, n, v0, c, out, ldo);
  }
  if (cols - c >= 4) {
    ReduceBlock<Scalar, NV, 4>(a, lda, b, ldb, n, v0, c, out, ldo);
    c += 4;
  }
  if (cols - c >= 2) {
    ReduceBlock<Scalar, NV, 2>(a, lda, b, ldb, n, v0, c, out, ldo);
    c += 2;
  }
  if (cols - c >= 1) {
    ReduceBlock<Scalar, NV, 1>(a, lda, b, ldb, n, v0, c, out, ldo);
  }
}

// out = A B^T: A is (packets * L) x n, B is cols x n (column strides lda,
// ldb), out is (packets * L) x cols with leading dimension ldo.
template <typename Scalar>
void Reduce(const Scalar* a, int lda, const Scalar* b, int ldb, int n,
            int packets, int cols, Scalar* out, int ldo) {
  if (QuadPackets(packets)) {
    for (int v = 0; v < packets; v += 4) {
      ReduceRows<Scalar, 4, 6>(a, lda, b, ldb, n, v, cols, out, ldo);
    }
    return;
  }
  int v = 0;
  for (; v + 3 <= packets; v += 3) {
    ReduceRows<Scalar, 3, 8>(a, lda, b, ldb, n, v, cols, out, ldo);
  }
  if (packets - v == 2) {
    ReduceRows<Scalar, 2, 8>(a, lda, b, ldb, n, v, cols, out, ldo);
  } else if (packets - v == 1) {
    ReduceRows<Scalar, 1, 8>(a, lda, b, ldb, n, v, cols, out, ldo);
  }
}

#if defined(__SANITIZE_ADDRESS__)
#define ROBOEMU_PANEL_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROBOEMU_PANEL_ASAN 1
#endif
#endif

// Returns a packet of from[0, count) and zeros, 0 < count < packet size,
// reading nothing past from[count - 1]. AVX-512 masked loads where the
// sanitizer cannot mistake them for an overrun; otherwise through a small
// buffer (a store-forwarding stall, ~10 times slower).
template <typename Scalar>
inline Packet<Scalar> LoadPartial(const Scalar* from, int count) {
#if defined(EIGEN_VECTORIZE_AVX512) && !defined(ROBOEMU_PANEL_ASAN)
  if constexpr (kPacketSize<Scalar> == 16 && std::is_same_v<Scalar, float>) {
    return _mm512_maskz_loadu_ps(static_cast<__mmask16>((1u << count) - 1u),
                                 from);
  } else if constexpr (kPacketSize<Scalar> == 8 &&
                       std::is_same_v<Scalar, double>) {
    return _mm512_maskz_loadu_pd(static_cast<__mmask8>((1u << count) - 1u),
                                 from);
  }
#endif
  Scalar partial[kPacketSize<Scalar>] = {};
  for (int i = 0; i < count; ++i) partial[i] = from[i];
  return Eigen::internal::ploadu<Packet<Scalar>>(partial);
}

// tanh of one packet, as TanhInPlace<Scalar>.
template <typename Scalar>
inline Packet<Scalar> PacketTanh(const Packet<Scalar>& x) {
  if constexpr (std::is_same_v<Scalar, double>) {
    return FastTanhOp().packetOp(x);
  } else {
    return FastTanhFloatOp().packetOp(x);
  }
}

// One tanh layer over n patterns: for each pattern p, the rows_pad units of
// out(., p) = tanh(W in(., p)), then out(units, p) = 1 (the ones row the next
// layer's bias multiplies). W is rows_pad x kdim with leading dimension
// rows_pad, zero padding rows (their units come out as tanh(0) = 0); `in`
// is kdim x n with column stride ld_in; `out` has column stride
// ld_out > units.
template <typename Scalar>
void TanhLayer(const Scalar* w, int rows_pad, int kdim, const Scalar* in,
               int ld_in, int n, int units, Scalar* out, int ld_out) {
  namespace ei = Eigen::internal;
  using P = Packet<Scalar>;
  constexpr int L = kPacketSize<Scalar>;
  auto epilogue = [out, ld_out](int v, int p, const P& acc) {
    ei::pstoreu(out + Eigen::Index{p} * ld_out + v * L,
                PacketTanh<Scalar>(acc));
  };
  Panel<Scalar>(w, rows_pad, kdim, in, ld_in, n, rows_pad / L, epilogue);
  for (int p = 0; p < n; ++p) out[Eigen::Index{p} * ld_out + units] = Scalar(1);
}

}  // namespace panel_internal
}  // namespace roboemu

#endif  // ROBOEMU_CORE_NN_PANEL_KERNELS_H_
