/* uk_study_json — the numbers a study collects from a case's summary.json
 * (the only code that includes json-c; the fields are docs/post.md's). */
#ifndef UK_STUDY_JSON_H
#define UK_STUDY_JSON_H

typedef struct {
    double T1;            /* s, periods.T[0] */
    double peak;          /* m, contact_line.max.value: the peak wave height on the wall */
    double peak_time;     /* s, its time */
    double peak_angle;    /* deg, its node's angle atan2(y, x) */
    double margin;        /* m, freeboard.margin */
    double api650;        /* m, estimates.api650.delta_s */
    double housner_ec8;   /* m, estimates.housner_ec8.d */
    double linear_mode;   /* m, estimates.linear_first_mode.d */
    double bond_force;    /* N, the larger of roof.bond_tension and |roof.bond_compression| */
    double wall_contacts; /* roof.wall_contact_rises */
} uk_study_summary;        /* NAN where the summary has null or no such field */

/* Read `path`; UK_ERR_INPUT naming it when it is not JSON or lacks periods/contact_line. */
int uk_study_json_summary(const char *path, uk_study_summary *out);

#endif
