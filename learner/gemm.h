#pragma once

namespace hbf {

/// C = op(A) op(B), or C += op(A) op(B) with `accumulate`, in float32 for
/// column-major matrices given by pointer and leading dimension (the
/// distance in floats between columns). C is m x n, op(A) m x k and op(B)
/// k x n; op(A) = A^T when `trans_a` (then A itself is k x m), likewise for
/// B. No allocation: packing buffers live on the stack (< 1 MiB).
///
/// With AVX-512 (the build's -march=native on this project's machines) this
/// is the project's own blocked kernel: operands packed into 48 x kc and
/// kc x 8 panels, a 48 x 8 register tile of 24 FMA accumulators, masked
/// edges. Eigen 3.4's kernel tiles 48 x 4 and reaches about two thirds of
/// the FMA ceiling on the DDPG layer shapes (docs/learner.md,
/// "Performance"). Without AVX-512 it falls back to Eigen's product.
/// Results differ from Eigen's only by summation order (float rounding).
void Gemm(int m, int n, int k, const float* a, int lda, bool trans_a,
          const float* b, int ldb, bool trans_b, float* c, int ldc,
          bool accumulate);

/// True when Gemm uses the AVX-512 kernel, false for the Eigen fallback.
bool GemmIsNative();

}  // namespace hbf
