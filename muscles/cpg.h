/* Coupled phase-oscillator central pattern generator for the robot
 * (Ijspeert 2008 style; shared/model/robot.md: open-loop CPG at 1.0 Hz,
 * hip and knee position targets). Pure C, no allocation.
 *
 * Oscillator i (one per output, i = 0 ... n-1, n <= NMN_CPG_MAX):
 *   dθ_i/dt = 2π f + Σ_j w_ij sin(θ_j − θ_i − φ_ij)     (RK4 per step)
 *   dr_i/dt = a (R_i − r_i),  dx_i/dt = a (X_i − x_i)   (exact per step)
 *   out_i   = x_i + r_i Σ_k=1..K (A_ik cos kθ_i + B_ik sin kθ_i)
 * A locked pair settles at θ_j − θ_i = φ_ij, so φ_ji should be −φ_ij.
 * Unlike Ijspeert's law the coupling is not weighted by r_j, so the
 * phase locking does not depend on the amplitudes (a zero amplitude does
 * not decouple a joint). Phases are kept wrapped to [0, 2π) with an
 * integer cycle count beside them, so rounding does not grow with time. */
#ifndef NMN_CPG_H
#define NMN_CPG_H

#include <stddef.h>

#define NMN_CPG_MAX 8
#define NMN_CPG_HARMONICS 6

/* Oscillator order of nmn_cpg_biped. */
enum { NMN_CPG_L_HIP = 0, NMN_CPG_L_KNEE = 1, NMN_CPG_R_HIP = 2, NMN_CPG_R_KNEE = 3 };

/* Constant parameters (may be changed between steps: amplitudes and
 * offsets then glide to the new targets at rate conv). */
typedef struct nmn_cpg_params {
  int n;                                /* oscillators = outputs, 1 ... NMN_CPG_MAX */
  double freq;                          /* intrinsic frequency f, Hz, >= 0 */
  double w[NMN_CPG_MAX][NMN_CPG_MAX];   /* w[i][j]: coupling of j onto i, 1/s */
  double phi[NMN_CPG_MAX][NMN_CPG_MAX]; /* φ[i][j]: phase bias, rad */
  double amp[NMN_CPG_MAX];              /* target amplitude R_i (output units) */
  double offset[NMN_CPG_MAX];           /* target offset X_i (output units) */
  double conv;                          /* a, 1/s, >= 0: amplitude/offset rate */
  int harmonics;                        /* K, 1 ... NMN_CPG_HARMONICS */
  double a[NMN_CPG_MAX][NMN_CPG_HARMONICS]; /* A_ik: cos of harmonic k+1 */
  double b[NMN_CPG_MAX][NMN_CPG_HARMONICS]; /* B_ik: sin of harmonic k+1 */
} nmn_cpg_params;

/* State: plain old data. */
typedef struct nmn_cpg {
  double theta[NMN_CPG_MAX]; /* phase, rad, wrapped to [0, 2π) */
  long cycles[NMN_CPG_MAX];  /* completed cycles (wraps) of each phase */
  double r[NMN_CPG_MAX];     /* amplitude */
  double x[NMN_CPG_MAX];     /* offset */
  double time;               /* s since init */
} nmn_cpg;

/* Biped defaults: 4 oscillators (L hip, L knee, R hip, R knee), frequency
 * freq (Hz); left and right in antiphase (φ = π, hips and knees), the knee
 * of each leg locked to its hip lagging by knee_lag rad (θ_knee = θ_hip −
 * knee_lag); w = 4 /s on every link (a locked pair converges at 2w = 8 /s,
 * i.e. within about half a 1 Hz cycle), conv = 2 /s; pattern out = r cos θ
 * with amp 1, offset 0 (the robot scene sets the real amplitudes, offsets
 * and harmonics). */
void nmn_cpg_biped(nmn_cpg_params *p, double freq, double knee_lag);

/* Returns 0, or -1 with a message naming the field in err (may be NULL). */
int nmn_cpg_check(const nmn_cpg_params *p, char *err, size_t errlen);

/* Starts at r = amp, x = offset and phases theta0[0 ... n-1] (rad), or, if
 * theta0 is NULL, at the locked pattern: θ_0 = 0 and each later oscillator
 * i placed at θ_j − φ_ij from the first j < i coupled to it (0 if none). */
void nmn_cpg_init(nmn_cpg *c, const nmn_cpg_params *p, const double theta0[]);

/* Advances by dt (s) and writes the n outputs of the new state to out
 * (may be NULL). */
void nmn_cpg_step(nmn_cpg *c, const nmn_cpg_params *p, double dt, double out[]);

/* Unwrapped phase of oscillator i: 2π·cycles + θ (rad). */
double nmn_cpg_phase(const nmn_cpg *c, int i);

/* The n outputs of the current state. */
void nmn_cpg_output(const nmn_cpg *c, const nmn_cpg_params *p, double out[]);

#endif
