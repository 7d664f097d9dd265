/* Solve NSCD contact problems written by `tribodem run --dump-nscd-steps ... --dump-nscd DIR`
 * with Siconos' 2D friction-contact solvers (libsiconos-numerics, the C library) and
 * compare them with tribodem's own NLGS solutions stored in the same file.
 *
 *   siconos_fc2d [--cpg] [--max-iter N] FILE.fc2d...
 *
 * The file (see crates/solvers/src/nscd/dump.rs) holds, per contact in (n, t) order, the
 * problem U = W R + q, R in the Coulomb cone of mu, Signorini on U_n; W as 2x2 blocks; the
 * warm start r0; and tribodem's solutions at several tolerances with their sweeps and times.
 *
 * Both solvers are judged by one measure, Siconos' own fc2d_compute_error (the natural-map
 * residual of the De Saxce formulation), on the problem scaled so that W's mean diagonal is 1
 * (a residual that weighs impulses and velocities alike) and |q| = 1e6 (Siconos divides by
 * |q| + 1, which is then the relative residual |F| / |q|): the same solution. tribodem's
 * own measure of the same residual (/nscd `residual`) is printed beside it. For each tribodem solution the program measures its error
 * e and runs Siconos' NSGS (sparse-block storage) from the same warm start to the same e,
 * and reports sweeps, seconds and how far the two solutions' velocities lie apart.
 * With --cpg it also runs Siconos' conjugate projected gradient (CPG, Renouf & Alart 2005;
 * dense storage, so only for problems of a few thousand contacts).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <FrictionContactProblem.h>
#include <Friction_cst.h>
#include <NonSmoothDrivers.h>
#include <NumericsMatrix.h>
#include <SolverOptions.h>
#include <SparseBlockMatrix.h>
#include <fc2d_compute_error.h>

typedef struct {
  double tolerance, seconds, residual;
  int sweeps, converged;
  double* r;
} Ours;

typedef struct {
  long step;
  int nc, nb, nsol;
  double *mu, *q, *r0;
  int *bi, *bj;
  double* bw; /* 4 per block: nn nt tn tt */
  Ours* sol;
} Dump;

static void die(const char* what, const char* file) {
  fprintf(stderr, "siconos_fc2d: %s: %s\n", file, what);
  exit(2);
}

static void expect(FILE* f, const char* word, const char* file) {
  char buf[64];
  if (fscanf(f, "%63s", buf) != 1 || strcmp(buf, word) != 0) die(word, file);
}

static Dump read_dump(const char* file) {
  Dump d = {0};
  FILE* f = fopen(file, "r");
  if (!f) die("cannot open", file);
  int version;
  expect(f, "tribodem-fc2d", file);
  if (fscanf(f, "%d", &version) != 1 || version != 1) die("not format version 1", file);
  expect(f, "step", file);
  if (fscanf(f, "%ld", &d.step) != 1) die("step", file);
  expect(f, "contacts", file);
  if (fscanf(f, "%d", &d.nc) != 1) die("contacts", file);
  expect(f, "blocks", file);
  if (fscanf(f, "%d", &d.nb) != 1) die("blocks", file);
  d.mu = malloc(sizeof(double) * d.nc);
  d.q = malloc(sizeof(double) * 2 * d.nc);
  d.r0 = malloc(sizeof(double) * 2 * d.nc);
  d.bi = malloc(sizeof(int) * d.nb);
  d.bj = malloc(sizeof(int) * d.nb);
  d.bw = malloc(sizeof(double) * 4 * d.nb);
  expect(f, "mu", file);
  for (int k = 0; k < d.nc; k++)
    if (fscanf(f, "%lf", &d.mu[k]) != 1) die("mu", file);
  expect(f, "q", file);
  for (int k = 0; k < 2 * d.nc; k++)
    if (fscanf(f, "%lf", &d.q[k]) != 1) die("q", file);
  expect(f, "r0", file);
  for (int k = 0; k < 2 * d.nc; k++)
    if (fscanf(f, "%lf", &d.r0[k]) != 1) die("r0", file);
  expect(f, "W", file);
  for (int k = 0; k < d.nb; k++)
    if (fscanf(f, "%d %d %lf %lf %lf %lf", &d.bi[k], &d.bj[k], &d.bw[4 * k], &d.bw[4 * k + 1],
               &d.bw[4 * k + 2], &d.bw[4 * k + 3]) != 6)
      die("W block", file);
  expect(f, "solutions", file);
  if (fscanf(f, "%d", &d.nsol) != 1) die("solutions", file);
  d.sol = calloc(d.nsol, sizeof(Ours));
  for (int s = 0; s < d.nsol; s++) {
    Ours* o = &d.sol[s];
    expect(f, "solution", file);
    if (fscanf(f, " tolerance %lf sweeps %d converged %d seconds %lf residual %lf", &o->tolerance,
               &o->sweeps, &o->converged, &o->seconds, &o->residual) != 5)
      die("solution header", file);
    o->r = malloc(sizeof(double) * 2 * d.nc);
    for (int k = 0; k < 2 * d.nc; k++)
      if (fscanf(f, "%lf", &o->r[k]) != 1) die("solution", file);
  }
  fclose(f);
  return d;
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* W / d in sparse-block storage, d = mean diagonal of W. */
static NumericsMatrix* scaled_matrix(const Dump* d, double scale) {
  int n = 2 * d->nc;
  NumericsMatrix* t = NM_create(NM_SPARSE, n, n);
  NM_triplet_alloc(t, 4 * d->nb);
  for (int k = 0; k < d->nb; k++)
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++)
        NM_entry(t, 2 * d->bi[k] + a, 2 * d->bj[k] + b, d->bw[4 * k + 2 * a + b] / scale);
  SparseBlockStructuredMatrix* sbm = SBM_new();
  if (SBM_from_csparse(2, NM_csc(t), sbm) != 0) die("SBM_from_csparse failed", "W");
  NM_free(t);
  return NM_new_SBM(n, n, sbm);
}

static double error_of(FrictionContactProblem* p, const double* r, double qnorm) {
  int n = 2 * p->numberOfContacts;
  double* u = malloc(sizeof(double) * n);
  double* z = malloc(sizeof(double) * n);
  memcpy(z, r, sizeof(double) * n);
  memcpy(u, p->q, sizeof(double) * n);
  NM_gemv(1.0, p->M, z, 1.0, u);
  double e = 0.0;
  fc2d_compute_error(p, z, u, 1.0, qnorm, &e);
  free(u);
  free(z);
  return e;
}

/* |U_a - U_b| / |q|: how far two solutions' local velocities lie apart. */
static double velocity_gap(FrictionContactProblem* p, const double* ra, const double* rb,
                           double qnorm) {
  int n = 2 * p->numberOfContacts;
  double* dr = calloc(n, sizeof(double));
  double* du = calloc(n, sizeof(double));
  for (int k = 0; k < n; k++) dr[k] = ra[k] - rb[k];
  NM_gemv(1.0, p->M, dr, 0.0, du);
  double s = 0.0;
  for (int k = 0; k < n; k++) s += du[k] * du[k];
  free(dr);
  free(du);
  return sqrt(s) / qnorm;
}

typedef struct {
  int info, iterations;
  double seconds, error;
  double* r;
} Run;

static Run solve(FrictionContactProblem* p, int solver, const double* r0, double tol, int max_iter,
                 double qnorm) {
  int n = 2 * p->numberOfContacts;
  Run run = {0};
  run.r = malloc(sizeof(double) * n);
  double* u = calloc(n, sizeof(double));
  memcpy(run.r, r0, sizeof(double) * n);
  SolverOptions* o = solver_options_create(solver);
  o->iparam[SICONOS_IPARAM_MAX_ITER] = max_iter;
  o->dparam[SICONOS_DPARAM_TOL] = tol;
  double t0 = now();
  run.info = fc2d_driver(p, run.r, u, o);
  run.seconds = now() - t0;
  run.iterations = o->iparam[SICONOS_IPARAM_ITER_DONE];
  run.error = error_of(p, run.r, qnorm);
  solver_options_delete(o);
  free(u);
  return run;
}

int main(int argc, char** argv) {
  int cpg = 0, max_iter = 100000;
  printf("| step | contacts | tribodem tol | tribodem sweeps | tribodem s | error (ours) | error | "
         "Siconos NSGS sweeps | Siconos s | Siconos error | time ratio | velocity gap |\n");
  printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "--cpg")) {
      cpg = 1;
      continue;
    }
    if (!strcmp(argv[a], "--max-iter") && a + 1 < argc) {
      max_iter = atoi(argv[++a]);
      continue;
    }
    Dump d = read_dump(argv[a]);
    int n = 2 * d.nc;
    double diag = 0.0;
    int nd = 0;
    for (int k = 0; k < d.nb; k++)
      if (d.bi[k] == d.bj[k]) {
        diag += d.bw[4 * k] + d.bw[4 * k + 3];
        nd += 2;
      }
    /* W' = W / d, R' = d R: the same solution, with impulses in velocity units */
    double scale = diag / nd;
    double qnorm = 0.0;
    for (int k = 0; k < n; k++) qnorm += d.q[k] * d.q[k];
    qnorm = sqrt(qnorm);
    NumericsMatrix* m = scaled_matrix(&d, scale);
    FrictionContactProblem* p = frictionContactProblem_new_with_data(2, d.nc, m, d.q, d.mu);
    double* r0 = malloc(sizeof(double) * n);
    for (int k = 0; k < n; k++) r0[k] = scale * d.r0[k];
    for (int s = 0; s < d.nsol; s++) {
      Ours* o = &d.sol[s];
      double* ours = malloc(sizeof(double) * n);
      for (int k = 0; k < n; k++) ours[k] = scale * o->r[k];
      double e = error_of(p, ours, qnorm);
      Run run = solve(p, SICONOS_FRICTION_2D_NSGS, r0, e, max_iter, qnorm);
      printf("| %ld | %d | %.3e%s | %d | %.3f | %.2e | %.2e | %d%s | %.3f | %.2e | %.2f | %.1e |\n",
             d.step, d.nc, o->tolerance, o->converged ? "" : " (cap)", o->sweeps, o->seconds,
             o->residual, e,
             run.iterations, run.info ? " (cap)" : "", run.seconds, run.error,
             run.seconds / o->seconds, velocity_gap(p, ours, run.r, qnorm));
      if (cpg) {
        Run c = solve(p, SICONOS_FRICTION_2D_CPG, r0, e, max_iter, qnorm);
        printf("|  | CPG (dense) |  |  |  |  |  | %d%s | %.3f | %.2e | %.2f | %.1e |\n", c.iterations,
               c.info ? " (cap)" : "", c.seconds, c.error, c.seconds / o->seconds,
               velocity_gap(p, ours, c.r, qnorm));
        free(c.r);
      }
      fflush(stdout);
      free(run.r);
      free(ours);
    }
    free(r0);
  }
  return 0;
}
