/* test_stability.c — RK4's step limit from the linearised truck (stability.c)
 * against vrsh-model(7), NUMERICS and against RK4 itself, stepped by hand here. */
#include "ctest.h"
#include "paper.h"
#include "stability.h"
#include <string.h>

static Stability limit_of(const Truck *t)
{
    Model m; Stability s = { 0 };
    char err[256];
    if (paper_model(&m, t, NULL, 20.0, err, sizeof err) || stability_rk4(m.veh, &s, err, sizeof err))
        printf("# %s\n", err);
    return s;
}

/* RK4 at step h from a 1e-9 perturbation of rest on a flat road: the
 * largest |coordinate| after n steps (grows past the perturbation only when
 * a mode is unstable; saturates near the friction's vmu scale) */
static double rk4_growth(const Truck *t, double h, int n)
{
    Model m; char err[256];
    paper_model(&m, t, NULL, 20.0, err, sizeof err);
    double y[PAPER_NSTATE] = { 0 }, k[4][PAPER_NSTATE], u[PAPER_NSTATE];
    for (int i = 0; i < PAPER_NDOF; i++) y[i] = 1e-9 * (1 + i % 3);
    for (int s = 0; s < n; s++) {
        double tt = s * h;
        model_rhs(&m, tt, y, k[0], NULL, NULL);
        for (int i = 0; i < PAPER_NSTATE; i++) u[i] = y[i] + 0.5 * h * k[0][i];
        model_rhs(&m, tt + 0.5 * h, u, k[1], NULL, NULL);
        for (int i = 0; i < PAPER_NSTATE; i++) u[i] = y[i] + 0.5 * h * k[1][i];
        model_rhs(&m, tt + 0.5 * h, u, k[2], NULL, NULL);
        for (int i = 0; i < PAPER_NSTATE; i++) u[i] = y[i] + h * k[2][i];
        model_rhs(&m, tt + h, u, k[3], NULL, NULL);
        for (int i = 0; i < PAPER_NSTATE; i++) y[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
    double worst = 0;
    for (int i = 0; i < PAPER_NDOF; i++) if (fabs(y[i]) > worst) worst = fabs(y[i]);
    return worst;
}

TEST(fastest_mode_is_the_friction_of_model_md_10)
{
    Truck t; truck_default(&t);
    Stability s = limit_of(&t);
    /* vrsh-model(7), NUMERICS: the fastest eigenvalue is about -1570 1/s; RK4 stable at
     * 1 ms and not at 2 ms; real axis limit 2.7853/|l| */
    NEAR(s.lambda_re, -1570, 0.01, 0);
    NEAR(s.lambda_im, 0, 0, 1e-6);
    NEAR(s.dt_max, 2.785293563 / -s.lambda_re, 1e-6, 0);
    CHECK(s.dt_max > 1e-3 && s.dt_max < 2e-3, "dt_max %g", s.dt_max);
    /* halving vmu doubles the friction's damping (about; the suspension
     * dampers do not scale): 1 ms becomes unstable, as vrsh-model(7), NUMERICS says */
    t.vmu = 0.005;
    Stability h = limit_of(&t);
    CHECK(h.dt_max < 1e-3 && h.dt_max > 0.45 * s.dt_max && h.dt_max < 0.55 * s.dt_max,
          "vmu/2: dt_max %g vs %g", h.dt_max, s.dt_max);
}

TEST(rk4_is_stable_just_below_the_limit_and_not_above)
{
    Truck t; truck_default(&t);
    Stability s = limit_of(&t);
    double below = rk4_growth(&t, 0.97 * s.dt_max, 3000);
    double above = rk4_growth(&t, 1.03 * s.dt_max, 3000);
    printf("# dt_max %.4g ms: max |q| after 3000 steps %.3g (0.97 dt_max), %.3g (1.03 dt_max)\n",
           1e3 * s.dt_max, below, above);
    CHECK(below < 3e-9, "below the limit the perturbation grew to %g", below);
    CHECK(above > 1e-6, "above the limit the perturbation stayed at %g", above);
}

int main(void)
{
    RUN(fastest_mode_is_the_friction_of_model_md_10);
    RUN(rk4_is_stable_just_below_the_limit_and_not_above);
    return ctest_failed != 0;
}
