// Accumulation kernels: the covariance of each term by propagation mode.
// docs/error-model.md §2.5, §2.7, §4.8; see propagate_impl.hpp.
#include "eou/propagate_impl.hpp"

namespace eou {

// docs/error-model.md §4.8: independent random-walk increments, var = σ²τ_j, each a systematic
// source acting on stations >= j. C_K = S0 Q Qᵀ − Q Hᵀ − H Qᵀ + M (+ finished sections).
template <class Emit>
void Propagator::Impl::accumulate_exact_rw(Plan &pl, std::size_t count, Emit &emit) {
    const double s2 = pl.sigma * pl.sigma;
    double *a = pl.acc;
    double *G = pl.rw_g;
    double *H = pl.rw_h;
    double *M = pl.rw_m;
    auto cov = [&](const double Q[3], double c[6]) { exact_rw_cov(pl, Q, c); };
    for (std::size_t j = 0; j < count; ++j) {
        if (fresh[j]) {
            double c[6];
            cov(G, c);
            for (int i = 0; i < 6; ++i)
                a[i] += c[i];
            pl.rw_s0 = 0;
            for (int i = 0; i < 3; ++i)
                G[i] = H[i] = 0;
            for (int i = 0; i < 6; ++i)
                M[i] = 0;
        }
        const double v = s2 * tau[j];
        pl.rw_s0 += v;
        for (int i = 0; i < 3; ++i)
            H[i] += v * G[i];
        M[0] += v * G[0] * G[0];
        M[1] += v * G[1] * G[1];
        M[2] += v * G[2] * G[2];
        M[3] += v * G[0] * G[1];
        M[4] += v * G[0] * G[2];
        M[5] += v * G[1] * G[2];
        const double Q[3] = {G[0] + cp[j] * q[0][j], G[1] + cp[j] * q[1][j],
                             G[2] + cp[j] * q[2][j]};
        double c[6];
        cov(Q, c);
        emit(j, a[0] + c[0], a[1] + c[1], a[2] + c[2], a[3] + c[3], a[4] + c[4], a[5] + c[5]);
        for (int i = 0; i < 3; ++i)
            G[i] += cpf[j] * q[i][j];
    }
}

// S/W/G terms (docs/error-model.md §2.5, §2.7): the running sum s of e* over earlier stations,
// e_K = s + σ(P_K·w) and C_K = e_K e_Kᵀ. kSplit: sections restart s, the finished sum going into
// acc as an independent source (§4.6); kVec: also store e_K (options.term_vectors). The flags
// are template parameters so that each variant's loop has no branch per station.
template <bool kSplit, bool kVec, class Emit>
void Propagator::Impl::accumulate_systematic(Plan &pl, std::size_t count, Emit &emit,
                                             double **vec) {
    const double sg = pl.sigma;
    double *s = pl.s;
    [[maybe_unused]] double *a = pl.acc;
    for (std::size_t j = 0; j < count; ++j) {
        if constexpr (kSplit) {
            if (fresh[j]) {
                a[0] += s[0] * s[0];
                a[1] += s[1] * s[1];
                a[2] += s[2] * s[2];
                a[3] += s[0] * s[1];
                a[4] += s[0] * s[2];
                a[5] += s[1] * s[2];
                s[0] = s[1] = s[2] = 0;
            }
        }
        const double w = wd[j], q0 = q[0][j], q1 = q[1][j], q2 = q[2][j];
        const double v0 = s[0] + sg * (pd[0][j] * w + cp[j] * q0);
        const double v1 = s[1] + sg * (pd[1][j] * w + cp[j] * q1);
        const double v2 = s[2] + sg * (pd[2][j] * w + cp[j] * q2);
        if constexpr (kSplit)
            emit(j, a[0] + v0 * v0, a[1] + v1 * v1, a[2] + v2 * v2, a[3] + v0 * v1, a[4] + v0 * v2,
                 a[5] + v1 * v2);
        else
            emit(j, v0 * v0, v1 * v1, v2 * v2, v0 * v1, v0 * v2, v1 * v2);
        if constexpr (kVec) {
            vec[0][j] = v0;
            vec[1][j] = v1;
            vec[2][j] = v2;
        }
        s[0] += sg * (pfd[0][j] * w + cpf[j] * q0);
        s[1] += sg * (pfd[1][j] * w + cpf[j] * q1);
        s[2] += sg * (pfd[2][j] * w + cpf[j] * q2);
    }
}

// docs/error-model.md §2.7: C for each station of the block, added to the totals (and stored per
// term).
void Propagator::Impl::accumulate(Plan &pl, std::size_t count, double **out, double **vec,
                                  double **incr) {
    const double sg = pl.sigma;
    double *tot[kComponents];
    for (int c = 0; c < kComponents; ++c)
        tot[c] = total[c].data();
    auto emit = [&](std::size_t j, double nn, double ee, double vv, double ne, double nv,
                    double ev) {
        tot[0][j] += nn;
        tot[1][j] += ee;
        tot[2][j] += vv;
        tot[3][j] += ne;
        tot[4][j] += nv;
        tot[5][j] += ev;
        if (out) {
            out[0][j] = nn;
            out[1][j] = ee;
            out[2][j] = vv;
            out[3][j] = ne;
            out[4][j] = nv;
            out[5][j] = ev;
        }
    };
    if (pl.random_including_k) {
        double *a = pl.acc;
        for (std::size_t j = 0; j < count; ++j) {
            const double e0 = sg * q[0][j], e1 = sg * q[1][j], e2 = sg * q[2][j];
            if (incr) {
                incr[0][j] = incr[3][j] = e0;
                incr[1][j] = incr[4][j] = e1;
                incr[2][j] = incr[5][j] = e2;
            }
            a[0] += e0 * e0;
            a[1] += e1 * e1;
            a[2] += e2 * e2;
            a[3] += e0 * e1;
            a[4] += e0 * e2;
            a[5] += e1 * e2;
            emit(j, a[0], a[1], a[2], a[3], a[4], a[5]);
        }
        return;
    }
    if (pl.mode == Propagation::Random) {
        double *a = pl.acc;
        for (std::size_t j = 0; j < count; ++j) {
            const double w = wd[j], q0 = q[0][j], q1 = q[1][j], q2 = q[2][j];
            const double s0 = sg * (pd[0][j] * w + cp[j] * q0);
            const double s1 = sg * (pd[1][j] * w + cp[j] * q1);
            const double s2 = sg * (pd[2][j] * w + cp[j] * q2);
            emit(j, a[0] + s0 * s0, a[1] + s1 * s1, a[2] + s2 * s2, a[3] + s0 * s1, a[4] + s0 * s2,
                 a[5] + s1 * s2);
            const double e0 = sg * (pfd[0][j] * w + cpf[j] * q0);
            const double e1 = sg * (pfd[1][j] * w + cpf[j] * q1);
            const double e2 = sg * (pfd[2][j] * w + cpf[j] * q2);
            if (incr) {
                incr[0][j] = s0;
                incr[1][j] = s1;
                incr[2][j] = s2;
                incr[3][j] = e0;
                incr[4][j] = e1;
                incr[5][j] = e2;
            }
            a[0] += e0 * e0;
            a[1] += e1 * e1;
            a[2] += e2 * e2;
            a[3] += e0 * e1;
            a[4] += e0 * e2;
            a[5] += e1 * e2;
        }
        return;
    }
    if (pl.exact_rw) {
        accumulate_exact_rw(pl, count, emit);
        return;
    }
    // S, W, G: one well, one leg -> identical (docs/error-model.md §2.5).
    if (pl.split_sections)
        accumulate_systematic<true, false>(pl, count, emit, nullptr);
    else if (vec)
        accumulate_systematic<false, true>(pl, count, emit, vec); // also stores e_K
    else
        accumulate_systematic<false, false>(pl, count, emit, nullptr);
}

} // namespace eou
