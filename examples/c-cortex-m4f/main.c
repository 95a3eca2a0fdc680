/* The exported f32 controller of specs/example1.toml (ctl.h/ctl.c, written by
 * `ftofc-design export-c`) in closed loop with the plant of plant.c for the spec's 100000
 * samples. It prints the same lines as the Rust firmware's `generated` run
 * (examples/cortex-m4f/src/lib.rs `closed_loop`): every 1000 samples the hex bits of
 * y, u, xih_1..3, and at the end the plant state and the FNV-1a hash of y, u, xih over every
 * sample, so that scripts/firmware-c-m4f.sh can compare them with the Rust output. */
#include "ctl.h"
#include "plant.h"
#include "io.h"
#include <stdint.h>

#define STEPS 100000u
#define PRINT_EVERY 1000u

/* Where firmware keeps a controller an interrupt handler steps: static RAM. */
static ctl_t controller;

static uint32_t bits(float v) {
    union {
        float f;
        uint32_t u;
    } b;
    b.f = v;
    return b.u;
}

static uint32_t fnv_add(uint32_t h, float v) {
    uint32_t b = bits(v);
    int i;
    for (i = 0; i < 4; i++) {
        h = (h ^ (b & 0xffu)) * 0x01000193u;
        b >>= 8;
    }
    return h;
}

/* The measured function: one step of the exported controller (never inlined: ctl.c is its
 * own translation unit, as in a firmware project). */
static float sample(float y) {
    return ctl_step(&controller, y);
}

int main(void) {
    static const float x0[PLANT_P] = {1.0f, -1.0f};
    const float dt = 0x1.a36e2ep-14f; /* 1e-4 in f32, the design dt */
    plant_t pl;
    uint32_t k, hash = 0x811c9dc5u;
    float xh[ctl_N];
    ctl_init(&controller);
    plant_init(&pl, x0, 1.0f);
    io_puts("ftofc-m4f: specs/example1.toml, p = 2, f32, dt = ");
    io_hex(bits(dt));
    io_puts(", 100000 samples\n");
    for (k = 0; k < STEPS; k++) {
        const float y = plant_y(&pl);
        const float u = sample(y);
        ctl_estimates(&controller, xh);
        hash = fnv_add(hash, y);
        hash = fnv_add(hash, u);
        hash = fnv_add(hash, xh[0]);
        hash = fnv_add(hash, xh[1]);
        hash = fnv_add(hash, xh[2]);
        if (k % PRINT_EVERY == 0u) {
            io_puts("generated k=");
            io_dec(k);
            io_puts(" y=");
            io_hex(bits(y));
            io_puts(" u=");
            io_hex(bits(u));
            io_puts(" xh=");
            io_hex(bits(xh[0]));
            io_puts(",");
            io_hex(bits(xh[1]));
            io_puts(",");
            io_hex(bits(xh[2]));
            io_puts("\n");
        }
        plant_euler(&pl, (float)k * dt, dt, u);
    }
    io_puts("generated end k=100000 x=");
    io_hex(bits(pl.x[0]));
    io_puts(",");
    io_hex(bits(pl.x[1]));
    io_puts(" fnv1a=");
    io_hex(hash);
    io_puts("\n");
    io_flush();
    return 0;
}
