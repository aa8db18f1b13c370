// A vectorised tanh for double. Eigen 3.4 vectorises tanh only for float;
// the hidden layer of Mlp<double> (SPEC §6) needs a fast one too.
//
// Formula (Cephes' tanh): for |x| < 0.625 the rational approximation
//   tanh(x) = x + x z P(z) / Q(z),  z = x^2
// (relative error below 3e-16 there); otherwise
//   tanh(x) = sign(x) (1 - 2 / (exp(2 min(|x|, 22)) + 1)),
// which has no cancellation for |x| >= 0.625, and where clamping at 22 is
// exact in double (1 - tanh(22) < 2^-60). The packet path evaluates both
// branches with Eigen's vectorised exp and blends them with a mask, so an
// expression such as m.unaryExpr(FastTanhOp()) runs in SIMD registers.
#ifndef ROBOEMU_CORE_FAST_TANH_H_
#define ROBOEMU_CORE_FAST_TANH_H_

#include <cmath>
#include <type_traits>

#include "core/eigen.h"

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
    const double ax = std::fabs(x);
    if (ax < kSmall) {
      const double z = x * x;
      const double p = (kP0 * z + kP1) * z + kP2;
      const double q = ((z + kQ0) * z + kQ1) * z + kQ2;
      return x + x * z * (p / q);
    }
    const double s = std::exp(2.0 * std::fmin(ax, kClamp));
    const double t = 1.0 - 2.0 / (s + 1.0);
    return x < 0 ? -t : t;
  }

  template <typename Packet>
  Packet packetOp(const Packet& x) const {
    namespace ei = Eigen::internal;
    const Packet ax = ei::pabs(x);
    const Packet z = ei::pmul(x, x);
    const Packet p = ei::pmadd(ei::pmadd(ei::pset1<Packet>(kP0), z,
                                         ei::pset1<Packet>(kP1)),
                               z, ei::pset1<Packet>(kP2));
    const Packet q = ei::pmadd(
        ei::pmadd(ei::padd(z, ei::pset1<Packet>(kQ0)), z,
                  ei::pset1<Packet>(kQ1)),
        z, ei::pset1<Packet>(kQ2));
    const Packet small = ei::padd(x, ei::pmul(ei::pmul(x, z), ei::pdiv(p, q)));
    const Packet clamped = ei::pmin(ax, ei::pset1<Packet>(kClamp));
    const Packet one = ei::pset1<Packet>(1.0);
    const Packet s = ei::pexp(ei::padd(clamped, clamped));
    const Packet t =
        ei::psub(one, ei::pdiv(ei::pset1<Packet>(2.0), ei::padd(s, one)));
    const Packet large = ei::pselect(ei::pcmp_lt(x, ei::pzero(x)),
                                     ei::pnegate(t), t);
    return ei::pselect(ei::pcmp_lt(ax, ei::pset1<Packet>(kSmall)), small,
                       large);
  }
};

// Replaces every coefficient of `m` by its tanh: Eigen's vectorised tanh
// for float, FastTanhOp for double.
template <typename Scalar>
void TanhInPlace(Eigen::Ref<MatrixX<Scalar>> m) {
  if constexpr (std::is_same_v<Scalar, double>) {
    m = m.unaryExpr(FastTanhOp());
  } else {
    m.array() = m.array().tanh();
  }
}

}  // namespace roboemu

namespace Eigen {
namespace internal {
template <>
struct functor_traits<roboemu::FastTanhOp> {
  enum {
    Cost = 40 * NumTraits<double>::MulCost,
    PacketAccess = (packet_traits<double>::HasExp != 0) &
                   (packet_traits<double>::HasDiv != 0) &
                   (packet_traits<double>::HasAbs != 0) &
                   (packet_traits<double>::HasMin != 0)
  };
};
}  // namespace internal
}  // namespace Eigen

#endif  // ROBOEMU_CORE_FAST_TANH_H_
