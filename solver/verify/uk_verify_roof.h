/* uk_verify_roof — the coupled liquid-roof model against the limp-roof theory
 * (docs/coupling.md, section 9): a roof (plate unless told) of a wanted areal mass in a
 * cylinder (R 0.5 m) or box tank (liquid depth 0.5 m), its first frequency
 * measured in free vibration, or a forced run's peak motion.  Shared by the
 * tests (tests/test_couple.c) and the sweep (bench_couple light). */
#ifndef UK_VERIFY_ROOF_H
#define UK_VERIFY_ROOF_H

#include <stddef.h>

typedef struct {
    int box;            /* 0: cylinder R 0.5 m; 1: box length x width */
    double length, width; /* m, box only (0: 1.0 x 0.3) */
    double ms;          /* kg/m^2 wanted: total roof mass / footprint */
    double gap;         /* m, rim gap (0: full cover) */
    int layers;         /* plate layers (0: 1) */
    double r;           /* m, particle radius (0: 0.02) */
    double young;       /* Pa (0: 1e4) */
    double thickness;   /* m, material.thickness (0: solid layers) */
    const char *type;   /* roof.type (NULL: plate) */
    const char *extra;  /* more roof keys, e.g. ", seal: {stiffness: 1e4}" (NULL: none) */
    const char *coupling; /* "implicit" | "explicit" (NULL: the default) */
    const char *model;  /* roof.model: "edem" | "linear" | "auto" (NULL: edem, the model these cases were made for) */
    double amp, freq;   /* sine excitation along x, m/s^2 and Hz (amp 0: none) */
    double mesh_size;   /* m (0: 0.06) */
} uk_verify_roof_case;

typedef struct {
    double ms, draft;   /* kg/m^2 and m as packed */
    double ratio;       /* m_s over the first mode's added mass rho / (k tanh k h') */
    double f, f_theory; /* Hz: measured first frequency, limp-roof theory */
    double peak;        /* m, largest particle motion from rest */
    double peak_heave;  /* m, largest vertical particle motion from rest */
    double peak_sway;   /* m, largest horizontal particle motion from rest (a free roof also turns) */
    double beyond_wall; /* m, largest distance a particle's surface reached past the wall (<= 0: never) */
    double added_mass;  /* spectral radius of the explicit scheme's amplification */
    size_t wall_events; /* particle-wall contacts made during the run */
    double wall_peak;   /* N, largest particle-wall contact force */
    double seal_peak;   /* N, largest net seal force */
    double first_past_t; /* s, when a particle's surface first reached past the wall (< 0: never) */
    int linear;          /* 1 when the linear roof ran: its monitor's findings below */
    int linear_held;     /* 1 while its checks passed */
    double linear_t;     /* s, its first violation */
    const char *linear_what;
    double linear_gap_t; /* s, when its monitor saw the rim gap close (< 0: never) */
    size_t particles, nodes;
    double wall_s;      /* s, setup and run */
    int status;         /* UK_OK, or the run's error (message in uk_error_message) */
} uk_verify_roof_result;

/* Free vibration for t_end s at a 0.01 s step from a roof velocity in the
 * first bare-tank mode's shape; the frequency from the zero crossings of the
 * bottom particles' heave projected on that mode.  Fills *out; returns
 * UK_OK, or the setup's error (a run's error is out->status with f = -1). */
int uk_verify_roof_free(const uk_verify_roof_case *c, double t_end, uk_verify_roof_result *out);

/* The case forced by its sine for t_end s: out->peak (and status). */
int uk_verify_roof_forced(const uk_verify_roof_case *c, double t_end, uk_verify_roof_result *out);

#endif
