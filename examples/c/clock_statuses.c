/* The controller's clock through the ftc C ABI: a scenario's TOML on stdin, then steps at
 * sample times that a real control thread produces (regular, jittered, repeated, backward,
 * missed, jumped), each checked against the status the C API documents, and the torque
 * written in every case finite. Prints one line per step: t, status, message; exits 1 on
 * the first unexpected status or non-finite torque.
 *
 * Usage: clock_statuses < scenarios/paper-fault.toml
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ftc.h"

#define MAX_TOML (1 << 20)

int main(void) {
    static char toml[MAX_TOML];
    size_t len = fread(toml, 1, MAX_TOML - 1, stdin);
    toml[len] = '\0';

    char err[8192];
    FtcController *ctl = ftc_controller_new(toml, err, sizeof err);
    if (!ctl) { fprintf(stderr, "error: %s\n", err); return 2; }
    size_t n = ftc_controller_dof(ctl);
    double h = ftc_controller_sample_period(ctl);
    double q[16] = {0.1, -0.2, 0.3}, qd[16] = {0.5, 0.2, -0.3}, tau[16];
    if (n > 16) { fprintf(stderr, "error: %zu joints\n", n); return 2; }

    struct { double t; int status; } steps[] = {
        {0.0, FTC_OK},
        {1.0, FTC_OK},
        {2.0, FTC_OK},
        {2.0, FTC_REPEATED_TIMESTAMP},
        {1.5, FTC_BACKWARD_TIMESTAMP},
        {3.04, FTC_OK},
        {6.04, FTC_SAMPLES_MISSED},
        {6.5, FTC_EARLY_SAMPLE},
        {1e9, FTC_CLOCK_JUMP},
        {1e9 + 1.0, FTC_OK},
    };
    int rc = 0;
    for (size_t k = 0; k < sizeof steps / sizeof steps[0]; k++) {
        double t = steps[k].t * h;
        int status = ftc_controller_step(ctl, t, q, qd, tau);
        printf("%.17g,%d,%s\n", t, status, ftc_status_message(status));
        for (size_t i = 0; i < n; i++) {
            if (!isfinite(tau[i])) { fprintf(stderr, "error: tau%zu = %g at t = %g\n", i + 1, tau[i], t); rc = 1; }
        }
        if (status != steps[k].status) {
            fprintf(stderr, "error: step %zu at t = %.17g: status %d, expected %d\n", k, t, status, steps[k].status);
            rc = 1;
        }
        if (rc) break;
    }
    ftc_controller_free(ctl);
    return rc;
}
