/* uk_results_edem — the roof's pore springs as a results file stores them
 * (/roof/bonds), taken from the EDEM roof of a run.  Writer side only: kept
 * apart from uk_results.c so that readers (ukiyane-post) link no EDEM code. */
#ifndef UK_RESULTS_EDEM_H
#define UK_RESULTS_EDEM_H

#include "uk_edem.h"
#include "uk_h5io.h"
#include "uk_roof.h"

/* The bonds of `sys`, which uk_edem_create made from `roof`: pairs in the
 * EDEM's order and rest lengths (the EDEM's reference length is the centre
 * distance in `roof`, computed here the same way).  *out is one allocation,
 * owned by the caller (uk_results_bonds_destroy). */
int uk_results_bonds_create(const uk_edem *sys, const uk_roof *roof, uk_h5io_bonds **out);
void uk_results_bonds_destroy(uk_h5io_bonds **bonds);

#endif
