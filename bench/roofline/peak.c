/* The machine's side of the roofline (docs/performance.md, "Roofline"): the
 * double-precision FMA rate of one core (scalar and in 256-bit vectors), the rate of its
 * independent square roots and divisions, and the bandwidth of its streaming reads at working
 * sets that live in L1, L2, L3 and memory.
 * Built by bench/roofline/peak.sh with gcc -O2 -march=native -fno-math-errno; prints `key=value` lines.
 * Each figure is the best of several repeats (the machine is shared; the best is the
 * machine's capability, the medians of the DEM benchmarks are what a run gets). */
#define _POSIX_C_SOURCE 199309L
#include <immintrin.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* FMAs on 12 independent accumulators of `lanes` doubles each (enough to cover the FMA
 * latency on two pipes): flops per second of one core. `lanes` 4 is a 256-bit vector, 1 a
 * scalar; the accumulators are plain variables, so they stay in registers. */
#define FMA_BODY(T, FMA)                                                                   \
    T a0 = seed, a1 = seed, a2 = seed, a3 = seed, a4 = seed, a5 = seed, a6 = seed, a7 = seed, \
      a8 = seed, a9 = seed, a10 = seed, a11 = seed;                                        \
    for (uint64_t i = 0; i < n; i++) {                                                     \
        a0 = FMA(a0, m, c); a1 = FMA(a1, m, c); a2 = FMA(a2, m, c); a3 = FMA(a3, m, c);     \
        a4 = FMA(a4, m, c); a5 = FMA(a5, m, c); a6 = FMA(a6, m, c); a7 = FMA(a7, m, c);     \
        a8 = FMA(a8, m, c); a9 = FMA(a9, m, c); a10 = FMA(a10, m, c); a11 = FMA(a11, m, c); \
    }                                                                                      \
    T total = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;

static double fma_flops_vector(void) {
    double best = 0;
    for (int r = 0; r < 5; r++) {
        const __m256d seed = _mm256_set1_pd(1.0), m = _mm256_set1_pd(0.999999), c = _mm256_set1_pd(1e-7);
        uint64_t n = 100000000;
        double t0 = now_s();
        FMA_BODY(__m256d, _mm256_fmadd_pd)
        double t = now_s() - t0;
        if (total[0] == 42.0) printf("#\n");
        double rate = (double)n * 12 * 4 * 2 / t;
        if (rate > best) best = rate;
    }
    return best;
}

/* The same with scalar FMAs (what code that is not vectorised can reach). */
static double fma_flops_scalar(void) {
    double best = 0;
    for (int r = 0; r < 5; r++) {
        const double seed = 1.0, m = 0.999999, c = 1e-7;
        uint64_t n = 100000000;
        double t0 = now_s();
        FMA_BODY(double, __builtin_fma)
        double t = now_s() - t0;
        if (total == 42.0) printf("#\n");
        double rate = (double)n * 12 * 2 / t;
        if (rate > best) best = rate;
    }
    return best;
}

/* Independent square roots and divisions on 8 accumulators (scalar and 256-bit): how many
 * per second the divider of one core gives (the contact law needs several per contact). */
#define DIV_BODY(T, OP)                                                                    \
    T a0 = seed, a1 = seed, a2 = seed, a3 = seed, a4 = seed, a5 = seed, a6 = seed, a7 = seed;  \
    for (uint64_t i = 0; i < n; i++) {                                                     \
        a0 = OP(a0); a1 = OP(a1); a2 = OP(a2); a3 = OP(a3);                                 \
        a4 = OP(a4); a5 = OP(a5); a6 = OP(a6); a7 = OP(a7);                                 \
    }                                                                                      \
    T total = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7;

static double scalar_sqrt(double x) { return __builtin_sqrt(x) + 1e-3; }
static double scalar_div(double x) { return 1.0 / x + 0.5; }
static __m256d vector_sqrt(__m256d x) { return _mm256_add_pd(_mm256_sqrt_pd(x), _mm256_set1_pd(1e-3)); }
static __m256d vector_div(__m256d x) { return _mm256_add_pd(_mm256_div_pd(_mm256_set1_pd(1.0), x), _mm256_set1_pd(0.5)); }

#define DIV_RATE(NAME, T, OP, SEED, LANES, FIRST)                                          \
    static double NAME(void) {                                                             \
        double best = 0;                                                                   \
        for (int r = 0; r < 5; r++) {                                                      \
            const T seed = SEED;                                                           \
            uint64_t n = 20000000;                                                         \
            double t0 = now_s();                                                           \
            DIV_BODY(T, OP)                                                                \
            double t = now_s() - t0;                                                       \
            if (FIRST(total) == 42.0) printf("#\n");                                       \
            double rate = (double)n * 8 * LANES / t;                                       \
            if (rate > best) best = rate;                                                  \
        }                                                                                  \
        return best;                                                                       \
    }
#define SCALAR_FIRST(x) (x)
#define VECTOR_FIRST(x) ((x)[0])
DIV_RATE(sqrt_rate_scalar, double, scalar_sqrt, 2.0, 1, SCALAR_FIRST)
DIV_RATE(div_rate_scalar, double, scalar_div, 2.0, 1, SCALAR_FIRST)
DIV_RATE(sqrt_rate_vector, __m256d, vector_sqrt, _mm256_set1_pd(2.0), 4, VECTOR_FIRST)
DIV_RATE(div_rate_vector, __m256d, vector_div, _mm256_set1_pd(2.0), 4, VECTOR_FIRST)

/* Bytes per second of summing an array of `bytes` bytes, read again and again. */
static double read_bandwidth(size_t bytes) {
    size_t n = bytes / sizeof(double);
    double *x = aligned_alloc(64, n * sizeof(double));
    for (size_t k = 0; k < n; k++) x[k] = 1.0 / (k + 1);
    size_t passes = (size_t)(4e9 / bytes) + 1;
    double best = 0;
    for (int r = 0; r < 5; r++) {
        __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0, s4 = s0, s5 = s0, s6 = s0, s7 = s0;
        double t0 = now_s();
        for (size_t p = 0; p < passes; p++) {
            for (size_t k = 0; k + 32 <= n; k += 32) {
                s0 = _mm256_add_pd(s0, _mm256_load_pd(x + k));
                s1 = _mm256_add_pd(s1, _mm256_load_pd(x + k + 4));
                s2 = _mm256_add_pd(s2, _mm256_load_pd(x + k + 8));
                s3 = _mm256_add_pd(s3, _mm256_load_pd(x + k + 12));
                s4 = _mm256_add_pd(s4, _mm256_load_pd(x + k + 16));
                s5 = _mm256_add_pd(s5, _mm256_load_pd(x + k + 20));
                s6 = _mm256_add_pd(s6, _mm256_load_pd(x + k + 24));
                s7 = _mm256_add_pd(s7, _mm256_load_pd(x + k + 28));
            }
            __asm__ volatile("" : "+x"(s0), "+x"(s1), "+x"(s2), "+x"(s3));
        }
        double t = now_s() - t0;
        __m256d s = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)),
                                  _mm256_add_pd(_mm256_add_pd(s4, s5), _mm256_add_pd(s6, s7)));
        if (s[0] == 42.0) printf("#\n");
        double rate = (double)passes * n * sizeof(double) / t;
        if (rate > best) best = rate;
    }
    free(x);
    return best;
}

int main(void) {
    double v = fma_flops_vector(), s = fma_flops_scalar();
    printf("fma_gflops_avx2=%.1f\n", v / 1e9);
    printf("fma_gflops_scalar=%.1f\n", s / 1e9);
    printf("sqrt_per_ns_scalar=%.2f\n", sqrt_rate_scalar() / 1e9);
    printf("div_per_ns_scalar=%.2f\n", div_rate_scalar() / 1e9);
    printf("sqrt_per_ns_avx2=%.2f\n", sqrt_rate_vector() / 1e9);
    printf("div_per_ns_avx2=%.2f\n", div_rate_vector() / 1e9);
    size_t sizes[] = {16 << 10, 256 << 10, 8 << 20, 512 << 20};
    const char *names[] = {"l1", "l2", "l3", "memory"};
    for (int k = 0; k < 4; k++) {
        double b = read_bandwidth(sizes[k]);
        printf("read_gbs_%s=%.1f working_set_kib=%zu\n", names[k], b / 1e9, sizes[k] >> 10);
    }
    return 0;
}
