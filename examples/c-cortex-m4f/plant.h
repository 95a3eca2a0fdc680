/* The plant of specs/example1.toml in float, the C transcription of
 * examples/cortex-m4f/src/plant.rs (same operations in the same order, so the same bits):
 * the integrator chain x1' = x2, x2' = b u + d(t), y = x1, explicit Euler, and
 * d(t) = (sin t + cos t) / 2 with a range-reduced Taylor sine (+ - * / and one cast). */
#ifndef PLANT_H
#define PLANT_H

#define PLANT_P 2

typedef struct {
    float x[PLANT_P];
    float b;
} plant_t;

void plant_init(plant_t *pl, const float x0[PLANT_P], float b);
float plant_y(const plant_t *pl);
void plant_euler(plant_t *pl, float t, float dt, float u);

#endif
