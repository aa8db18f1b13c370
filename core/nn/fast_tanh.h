// A vectorised tanh for double. Eigen 3.4 vectorises tanh only for float;
// the hidden layer of Mlp<double> (docs/model.md §6) and every query of a
// trained emulator need a fast one too.
//
// Formula (Cephes' tanh): for |x| < 0.625 the rational approximation
//   tanh(x) = x + x z P(z) / Q(z),  z = x^2
// (relative error below 3e-16 there); otherwise
//   tanh(x) = sign(x) (1 - 2 / (exp(2 min(|x|, 22)) + 1)),
// which has no cancellation for |x| >= 0.625, and where clamping at 22 is
// exact in double (1 - tanh(22) < 2^-60). Both branches are evaluated on
// the whole packet and blended with a mask, and neither uses the divider,
// whose throughput (one packet per ~16 cycles) would cost more than all the
// rest: exp(y) is 2^k e^r with r = y - k ln 2 in [-ln 2 / 2, ln 2 / 2] and
// e^r its Taylor polynomial of degree 13 (truncation below 5e-18), and the
// one quotient of either branch is a reciprocal estimate refined by Newton
// steps. The scalar path runs the packet path on one lane, so every element
// has the same bits wherever it sits in a matrix.
#ifndef ROBOEMU_CORE_NN_FAST_TANH_H_
#define ROBOEMU_CORE_NN_FAST_TANH_H_

#include <cmath>
#include <type_traits>

#include "core/base/eigen.h"

namespace roboemu {

// Eigen unary functor computing tanh of doubles (see the file comment).
struct FastTanhOp {
  static constexpr double kSmall = 0.625;
  static constexpr double kClamp = 22.0;
  static constexpr double kP0 = -9.64399179425052238628E-1;
  static constexpr double kP1 = -9.92877231001918586564E1;
  static constexpr double kP2 = -1.61468768441708447952E3;
  static constexpr double kQ0 = 1.12811678491632931402E2;
  static constexpr double kQ1 = 2.23548839060100448583E3;
  static constexpr double kQ2 = 4.84406305325125486048E3;

  double operator()(const double& x) const {
    return Eigen::internal::pfirst(
        packetOp(Eigen::internal::pset1<
                 typename Eigen::internal::packet_traits<double>::type>(x)));
  }

  template <typename Packet>
  Packet packetOp(const Packet& x) const {
    namespace ei = Eigen::internal;
    const Packet ax = ei::pabs(x);
    const Packet z = ei::pmul(x, x);
    const Packet p =
        ei::pmadd(ei::pmadd(ei::pset1<Packet>(kP0), z, ei::pset1<Packet>(kP1)),
                  z, ei::pset1<Packet>(kP2));
    const Packet q = ei::pmadd(ei::pmadd(ei::padd(z, ei::pset1<Packet>(kQ0)), z,
                                         ei::pset1<Packet>(kQ1)),
                               z, ei::pset1<Packet>(kQ2));
    const Packet clamped = ei::pmin(ax, ei::pset1<Packet>(kClamp));
    const Packet one = ei::pset1<Packet>(1.0);
    const Packet s = ExpOfSmallPositive(ei::padd(clamped, clamped));
    // One quotient for both branches, lane by lane.
    const Packet is_small = ei::pcmp_lt(ax, ei::pset1<Packet>(kSmall));
    const Packet ratio =
        Divide(ei::pselect(is_small, ei::pmul(ei::pmul(x, z), p),
                           ei::pset1<Packet>(2.0)),
               ei::pselect(is_small, q, ei::padd(s, one)));
    const Packet small = ei::padd(x, ratio);
    const Packet t = ei::psub(one, ratio);
    const Packet large =
        ei::pselect(ei::pcmp_lt(x, ei::pzero(x)), ei::pnegate(t), t);
    return ei::pselect(is_small, small, large);
  }

 private:
  // exp(y) for y in [0, 2 kClamp]: 2^k e^r, k = round(y / ln 2), r reduced
  // with ln 2 in two parts (Cephes' C1 has few bits, so k C1 is exact).
  template <typename Packet>
  static Packet ExpOfSmallPositive(const Packet& y) {
    namespace ei = Eigen::internal;
    // Adding 1.5 * 2^52 rounds to an integer (round to nearest).
    const Packet round_magic = ei::pset1<Packet>(6755399441055744.0);
    const Packet k = ei::psub(
        ei::pmadd(y, ei::pset1<Packet>(1.4426950408889634074), round_magic),
        round_magic);
    Packet r =
        ei::pmadd(ei::pnegate(k), ei::pset1<Packet>(0.693145751953125), y);
    r = ei::pmadd(ei::pnegate(k), ei::pset1<Packet>(1.42860682030941723212e-6),
                  r);
    // Estrin's scheme over c_n = 1/n!, n <= 13: four levels of independent
    // multiply-adds rather than a chain of thirteen.
    const Packet r2 = ei::pmul(r, r);
    const Packet r4 = ei::pmul(r2, r2);
    const Packet r8 = ei::pmul(r4, r4);
    auto pair = [&r](double c0, double c1) {
      return ei::pmadd(ei::pset1<Packet>(c1), r, ei::pset1<Packet>(c0));
    };
    const Packet e01 = pair(1.0, 1.0), e23 = pair(1.0 / 2, 1.0 / 6),
                 e45 = pair(1.0 / 24, 1.0 / 120),
                 e67 = pair(1.0 / 720, 1.0 / 5040),
                 e89 = pair(1.0 / 40320, 1.0 / 362880),
                 e1011 = pair(1.0 / 3628800, 1.0 / 39916800),
                 e1213 = pair(1.0 / 479001600, 1.0 / 6227020800);
    const Packet e03 = ei::pmadd(e23, r2, e01), e47 = ei::pmadd(e67, r2, e45),
                 e811 = ei::pmadd(e1011, r2, e89);
    const Packet e07 = ei::pmadd(e47, r4, e03),
                 e813 = ei::pmadd(e1213, r4, e811);
    const Packet e = ei::pmadd(e813, r8, e07);
    return ei::pmul(e, PowerOfTwo(k));
  }

  // 2^k for whole k in [0, 64].
  template <typename Packet>
  static Packet PowerOfTwo(const Packet& k) {
    namespace ei = Eigen::internal;
#ifdef EIGEN_VECTORIZE_AVX512
    if constexpr (ei::unpacket_traits<Packet>::size == 8) {
      // k + 1023 lands in the low mantissa bits of 2^52 + k + 1023; shifted
      // into the exponent field, it is the biased exponent of 2^k.
      const Packet biased = ei::padd(k, ei::pset1<Packet>(4503599627371519.0));
      return _mm512_castsi512_pd(
          _mm512_slli_epi64(_mm512_castpd_si512(biased), 52));
    }
#endif
    return ei::pldexp(ei::pset1<Packet>(1.0), k);
  }

  // num / den for den > 0: a 14-bit reciprocal estimate, one Newton step
  // (error ~2^-28), then one correction of the quotient by its residual,
  // which squares that error again.
  template <typename Packet>
  static Packet Divide(const Packet& num, const Packet& den) {
    namespace ei = Eigen::internal;
#ifdef EIGEN_VECTORIZE_AVX512
    if constexpr (ei::unpacket_traits<Packet>::size == 8) {
      const Packet one = ei::pset1<Packet>(1.0);
      Packet r = _mm512_rcp14_pd(den);
      r = ei::pmadd(r, ei::pmadd(ei::pnegate(den), r, one), r);
      const Packet q = ei::pmul(num, r);
      return ei::pmadd(ei::pmadd(ei::pnegate(den), q, num), r, q);
    }
#endif
    return ei::pdiv(num, den);
  }
};

// Eigen unary functor computing tanh of floats: Eigen 3.4's rational
// approximation (generic_fast_tanh_float: clamp to +-7.9988, odd degree-13
// over even degree-6 polynomial), with the division p / q done, on AVX-512,
// as q's 14-bit reciprocal estimate refined by one Newton step (relative
// error ~2^-28, below float rounding): a packet division has a throughput
// of one per ~10 cycles, more than the rest of tanh together, and the hidden
// layer applies tanh to every unit. The odd factor x is applied last,
// x * (p(x^2) / q(x^2)), so tiny arguments need no special case (Eigen
// returns x itself below 4e-4): the ratio is then within 2 ulps of 1 and no
// intermediate underflows.
struct FastTanhFloatOp {
  float operator()(const float& x) const {
    return Eigen::internal::pfirst(
        packetOp(Eigen::internal::pset1<
                 typename Eigen::internal::packet_traits<float>::type>(x)));
  }

  template <typename Packet>
  Packet packetOp(const Packet& a_x) const {
    namespace ei = Eigen::internal;
    const Packet x =
        ei::pmax(ei::pmin(a_x, ei::pset1<Packet>(7.99881172180175781f)),
                 ei::pset1<Packet>(-7.99881172180175781f));
    const Packet x2 = ei::pmul(x, x);
    Packet p = ei::pmadd(x2, ei::pset1<Packet>(-2.76076847742355e-16f),
                         ei::pset1<Packet>(2.00018790482477e-13f));
    p = ei::pmadd(x2, p, ei::pset1<Packet>(-8.60467152213735e-11f));
    p = ei::pmadd(x2, p, ei::pset1<Packet>(5.12229709037114e-08f));
    p = ei::pmadd(x2, p, ei::pset1<Packet>(1.48572235717979e-05f));
    p = ei::pmadd(x2, p, ei::pset1<Packet>(6.37261928875436e-04f));
    p = ei::pmadd(x2, p, ei::pset1<Packet>(4.89352455891786e-03f));
    Packet q = ei::pmadd(x2, ei::pset1<Packet>(1.19825839466702e-06f),
                         ei::pset1<Packet>(1.18534705686654e-04f));
    q = ei::pmadd(x2, q, ei::pset1<Packet>(2.26843463243900e-03f));
    q = ei::pmadd(x2, q, ei::pset1<Packet>(4.89352518554385e-03f));
    return ei::pmul(x, Divide(p, q));
  }

 private:
  template <typename Packet>
  static Packet Divide(const Packet& p, const Packet& q) {
#ifdef EIGEN_VECTORIZE_AVX512
    if constexpr (Eigen::internal::unpacket_traits<Packet>::size == 16) {
      namespace ei = Eigen::internal;
      // q >= 4.89e-3 > 0: the estimate is finite and the step converges.
      Packet r = _mm512_rcp14_ps(q);
      r = ei::pmul(r, ei::pmadd(ei::pnegate(q), r, ei::pset1<Packet>(2.0f)));
      return ei::pmul(p, r);
    }
#endif
    return Eigen::internal::pdiv(p, q);
  }
};

// Replaces every coefficient of `m` by its tanh: FastTanhFloatOp for float,
// FastTanhOp for double.
template <typename Scalar>
void TanhInPlace(Eigen::Ref<MatrixX<Scalar>> m) {
  if constexpr (std::is_same_v<Scalar, double>) {
    m = m.unaryExpr(FastTanhOp());
  } else {
    m = m.unaryExpr(FastTanhFloatOp());
  }
}

}  // namespace roboemu

namespace Eigen {
namespace internal {
template <>
struct functor_traits<roboemu::FastTanhOp> {
  enum {
    Cost = 40 * NumTraits<double>::MulCost,
    PacketAccess = (packet_traits<double>::HasDiv != 0) &
                   (packet_traits<double>::HasAbs != 0) &
                   (packet_traits<double>::HasMin != 0)
  };
};
template <>
struct functor_traits<roboemu::FastTanhFloatOp> {
  enum {
    Cost = 20 * NumTraits<float>::MulCost,
    PacketAccess = (packet_traits<float>::HasDiv != 0) &
                   (packet_traits<float>::HasMin != 0) &
                   (packet_traits<float>::HasMax != 0)
  };
};
}  // namespace internal
}  // namespace Eigen

#endif  // ROBOEMU_CORE_NN_FAST_TANH_H_
