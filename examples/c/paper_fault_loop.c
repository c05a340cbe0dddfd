/* The paper-fault closed loop through the ftc C ABI.
 *
 * Builds the controller and the true plant from one scenario file and closes the loop at the
 * scenario's sample period for its duration, as ftc's own simulator does: at t = k h measure
 * the plant state, step the controller, print the sample, then advance the plant one sample
 * with that torque held. Prints a header, then one CSV line per sample: t, q1..qN, tau1..tauN.
 *
 * Usage: paper_fault_loop [SCENARIO.toml]   (default scenarios/paper-fault.toml)
 */
#include <stdio.h>
#include <stdlib.h>

#include "ftc.h"

/* The whole file as a NUL-terminated string, or NULL. */
static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *text = NULL;
    size_t len = 0, cap = 0, n;
    char chunk[4096];
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (len + n + 1 > cap) {
            cap = 2 * (len + n + 1);
            char *grown = realloc(text, cap);
            if (!grown) { free(text); fclose(f); return NULL; }
            text = grown;
        }
        for (size_t i = 0; i < n; i++) text[len + i] = chunk[i];
        len += n;
    }
    fclose(f);
    if (!text) text = calloc(1, 1);
    else text[len] = '\0';
    return text;
}

int main(int argc, char **argv) {
    const char *path = argc > 1 ? argv[1] : "scenarios/paper-fault.toml";
    char *toml = read_file(path);
    if (!toml) { fprintf(stderr, "error: cannot read %s\n", path); return 2; }

    char err[8192];
    FtcController *ctl = ftc_controller_new(toml, err, sizeof err);
    if (!ctl) { fprintf(stderr, "error: %s\n", err); free(toml); return 2; }
    FtcPlant *plant = ftc_plant_new(toml, err, sizeof err);
    free(toml);
    if (!plant) { fprintf(stderr, "error: %s\n", err); ftc_controller_free(ctl); return 2; }

    size_t n = ftc_controller_dof(ctl);
    double h = ftc_controller_sample_period(ctl);
    size_t intervals = ftc_plant_intervals(plant);
    double *q = malloc(n * sizeof *q), *qd = malloc(n * sizeof *qd), *tau = malloc(n * sizeof *tau);
    if (!q || !qd || !tau) { fprintf(stderr, "error: out of memory\n"); return 2; }

    printf("t");
    for (size_t i = 1; i <= n; i++) printf(",q%zu", i);
    for (size_t i = 1; i <= n; i++) printf(",tau%zu", i);
    printf("\n");

    int rc = 0;
    for (size_t k = 0; k <= intervals; k++) {
        double t = (double)k * h;
        ftc_plant_state(plant, q, qd);
        int status = ftc_controller_step(ctl, t, q, qd, tau);
        /* Any status but "observer diverged" means this sample's torque is only the safe
         * output: the simulator stops before recording it, and so does this loop. */
        if (status != FTC_OK && status != FTC_OBSERVER_DIVERGED) {
            fprintf(stderr, "error: step at t = %.4f s: %s (status %d)\n", t, ftc_status_message(status), status);
            rc = 1;
            break;
        }
        printf("%.17g", t);
        for (size_t i = 0; i < n; i++) printf(",%.17g", q[i]);
        for (size_t i = 0; i < n; i++) printf(",%.17g", tau[i]);
        printf("\n");
        if (status == FTC_OBSERVER_DIVERGED) {
            fprintf(stderr, "error: step at t = %.4f s: %s\n", t, ftc_status_message(status));
            rc = 1;
            break;
        }
        if (k < intervals && ftc_plant_step(plant, tau, NULL, NULL) != FTC_OK) {
            fprintf(stderr, "error: plant step at t = %.4f s failed\n", t);
            rc = 1;
            break;
        }
    }

    free(q); free(qd); free(tau);
    ftc_plant_free(plant);
    ftc_controller_free(ctl);
    return rc;
}
