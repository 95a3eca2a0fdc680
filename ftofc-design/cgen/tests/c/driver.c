/* The bit-identity test's driver (tests/c_matches_rust.rs): reads samples from stdin, runs
 * the exported controller `ctl` on them and writes every result to stdout, in the byte
 * layout the Rust side writes for the generated controller on the same samples.
 *
 * stdin:  uint32 count, then per sample: uint8 op, real y, real r[ctl_N], real dt
 * stdout: per sample: int32 rc, real u, real xh[ctl_N], then the rest of the state: real
 *         q_o, comp_o, q_c, comp_c, t_off, uint64 k, n_o, n_c; at the end uint64 samples,
 *         uint64 nonfinite, real last_u
 * op: 0..5 step, step_tracking, step_trajectory and their _with_period; 6..11 the try_
 * forms in the same order; 12 reset_to(y). */
#include "ctl.h"
#include <stdint.h>
#include <stdio.h>

static int get(void *p, size_t size) {
    return fread(p, size, 1, stdin) == 1;
}

static void put(const void *p, size_t size) {
    (void)fwrite(p, size, 1, stdout);
}

int main(void) {
    ctl_t c;
    uint32_t count, i;
    ctl_init(&c);
    if (!get(&count, sizeof count)) {
        return 2;
    }
    for (i = 0; i < count; i++) {
        uint8_t op;
        ctl_real y, r[ctl_N], dt, u = 0, xh[ctl_N];
        int32_t rc = 0;
        if (!get(&op, 1) || !get(&y, sizeof y) || !get(r, sizeof r) || !get(&dt, sizeof dt)) {
            return 2;
        }
        switch (op) {
        case 0: u = ctl_step(&c, y); break;
        case 1: u = ctl_step_tracking(&c, y, r[0]); break;
        case 2: u = ctl_step_trajectory(&c, y, r); break;
        case 3: u = ctl_step_with_period(&c, y, dt); break;
        case 4: u = ctl_step_tracking_with_period(&c, y, r[0], dt); break;
        case 5: u = ctl_step_trajectory_with_period(&c, y, r, dt); break;
        case 6: rc = ctl_try_step(&c, y, &u); break;
        case 7: rc = ctl_try_step_tracking(&c, y, r[0], &u); break;
        case 8: rc = ctl_try_step_trajectory(&c, y, r, &u); break;
        case 9: rc = ctl_try_step_with_period(&c, y, dt, &u); break;
        case 10: rc = ctl_try_step_tracking_with_period(&c, y, r[0], dt, &u); break;
        case 11: rc = ctl_try_step_trajectory_with_period(&c, y, r, dt, &u); break;
        default: ctl_reset_to(&c, y); break;
        }
        ctl_estimates(&c, xh);
        put(&rc, sizeof rc);
        put(&u, sizeof u);
        put(xh, sizeof xh);
        put(&c.q_o, sizeof c.q_o);
        put(&c.comp_o, sizeof c.comp_o);
        put(&c.q_c, sizeof c.q_c);
        put(&c.comp_c, sizeof c.comp_c);
        put(&c.t_off, sizeof c.t_off);
        put(&c.k, sizeof c.k);
        put(&c.n_o, sizeof c.n_o);
        put(&c.n_c, sizeof c.n_c);
    }
    {
        uint64_t k = ctl_samples(&c), skipped = ctl_nonfinite_count(&c);
        ctl_real last = ctl_last_u(&c);
        put(&k, sizeof k);
        put(&skipped, sizeof skipped);
        put(&last, sizeof last);
    }
    return 0;
}
