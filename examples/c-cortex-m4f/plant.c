/* See plant.h: examples/cortex-m4f/src/plant.rs in C. */
#include "plant.h"
#include <stdint.h>

/* core::f32::consts::PI and FRAC_PI_2, and the split 2 pi of plant.rs. */
static const float PI_F = 0x1.921fb6p+1f;
static const float FRAC_PI_2_F = 0x1.921fb6p+0f;
static const float TWO_PI_HI = 6.28125f;
static const float TWO_PI_LO = 1.9353072e-3f;
static const float INV_TWO_PI = 0.15915494f;

static float sin_f(float x) {
    const float n = (float)(uint32_t)((x + PI_F) * INV_TWO_PI);
    float r = (x - n * TWO_PI_HI) - n * TWO_PI_LO;
    float r2, poly;
    if (r > FRAC_PI_2_F) {
        r = PI_F - r;
    } else if (r < -FRAC_PI_2_F) {
        r = -PI_F - r;
    }
    r2 = r * r;
    poly = 1.0f - r2 / 6.0f * (1.0f - r2 / 20.0f * (1.0f - r2 / 42.0f * (1.0f - r2 / 72.0f * (1.0f - r2 / 110.0f))));
    return r * poly;
}

static float disturbance(float t) {
    return 0.5f * (sin_f(t) + sin_f(t + FRAC_PI_2_F));
}

void plant_init(plant_t *pl, const float x0[PLANT_P], float b) {
    int i;
    for (i = 0; i < PLANT_P; i++) {
        pl->x[i] = x0[i];
    }
    pl->b = b;
}

float plant_y(const plant_t *pl) {
    return pl->x[0];
}

void plant_euler(plant_t *pl, float t, float dt, float u) {
    float x[PLANT_P];
    int i;
    for (i = 0; i < PLANT_P; i++) {
        x[i] = pl->x[i];
    }
    for (i = 0; i < PLANT_P; i++) {
        const float rate = i + 1 < PLANT_P ? x[i + 1] : pl->b * u + disturbance(t);
        pl->x[i] = x[i] + dt * rate;
    }
}
