/* uk_roof_edem — the EDEM particle system (uk_edem.h) as a roof model
 * (uk_roof_model.h).  Its static balance (equilibrate): every particle
 * column's vertical pore springs pre-compressed by the weight above, then,
 * when the columns are out of balance (a pontoon heavier than the deck), a
 * mass-damped settling on the hydrostatic support (docs/coupling.md); the
 * rim seal is detached meanwhile and attached to the settled roof. */
#ifndef UK_ROOF_EDEM_H
#define UK_ROOF_EDEM_H

#include "uk_edem.h"
#include "uk_roof_model.h"

/* Wrap sys (taken: destroyed with the model). */
int uk_roof_edem_create(uk_edem *sys, uk_roof_model **out);

/* The EDEM behind a roof model, or NULL when the model is not EDEM. */
uk_edem *uk_roof_edem_system(const uk_roof_model *roof);

/* Pre-compress the vertical pore springs of every particle column by the
 * weight above it (the static state of columns floating on their own
 * share; exact for the layered plate). */
int uk_roof_edem_precompress(uk_edem *sys, const uk_roof *roof, double gravity);

#endif
