/* uk_checkpoint — the slots of a run's checkpoint (docs/formats.md,
 * /checkpoint): a header and the run's raw state (uk_ckpt), two slots used
 * in turn, so that a slot being overwritten when the process dies leaves
 * the other one whole.  The header names the run (a fingerprint of its
 * mesh, scene and plan), how many records the file held and the step the
 * state is at, and a checksum over both. */
#ifndef UK_CHECKPOINT_H
#define UK_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "uk_mesh.h"
#include "uk_plan.h"
#include "uk_scene.h"

typedef struct {
    uint64_t magic;       /* UK_CHECKPOINT_MAGIC */
    uint64_t fingerprint; /* uk_checkpoint_fingerprint of the run */
    uint64_t records;     /* records in the file when the state was taken */
    uint64_t step;        /* the steps done */
    uint64_t ordinal;     /* checkpoints at records so far (this one included when it is at a record) */
    uint64_t bytes;       /* bytes of state after the header */
    uint64_t checksum;    /* FNV-1a of the fields above and the state */
    uint64_t spare;
} uk_checkpoint_header;

#define UK_CHECKPOINT_MAGIC UINT64_C(0x31305450434b4b55) /* "UKKCPT01" */

/* Mesh, scene text, plan (step, steps, records) and slot size: what a run
 * that resumes another must share with it. */
uint64_t uk_checkpoint_fingerprint(const uk_mesh *mesh, const uk_scene *scene, const uk_plan *plan, size_t slot_bytes);

/* Fill slot's header (its state of h->bytes bytes follows it) with its checksum. */
void uk_checkpoint_seal(unsigned char *slot, uk_checkpoint_header h);

/* Of two slots of slot_bytes each, the newest whole one of this run
 * (fingerprint) taken at most `records` records into the file: its index
 * in *which and its header in *h; errors name `path`. */
int uk_checkpoint_pick(const unsigned char *slots, size_t slot_bytes, uint64_t fingerprint, size_t records,
                       const char *path, int *which, uk_checkpoint_header *h);

#endif
