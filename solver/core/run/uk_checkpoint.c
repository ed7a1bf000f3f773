#include "uk_checkpoint.h"

#include <string.h>

#include "uk_ckpt.h"
#include "uk_error.h"

uint64_t uk_checkpoint_fingerprint(const uk_mesh *mesh, const uk_scene *scene, const uk_plan *plan, size_t slot_bytes)
{
    uint64_t h = UK_CKPT_HASH0;
    const uint64_t sizes[] = {mesh ? mesh->n_nodes : 0, mesh ? mesh->n_tris : 0, plan->n_steps, plan->output_every,
                              slot_bytes};
    h = uk_ckpt_hash(h, sizes, sizeof sizes);
    h = uk_ckpt_hash(h, &plan->dt, sizeof plan->dt);
    if (mesh) {
        h = uk_ckpt_hash(h, mesh->nodes, 3 * mesh->n_nodes * sizeof *mesh->nodes);
        h = uk_ckpt_hash(h, mesh->tris, 3 * mesh->n_tris * sizeof *mesh->tris);
        h = uk_ckpt_hash(h, mesh->tags, mesh->n_tris * sizeof *mesh->tags);
    }
    if (scene->text) h = uk_ckpt_hash(h, scene->text, strlen(scene->text));
    return h;
}

static uint64_t checksum(const unsigned char *slot, const uk_checkpoint_header *h)
{
    uint64_t c = uk_ckpt_hash(UK_CKPT_HASH0, h, offsetof(uk_checkpoint_header, checksum));
    return uk_ckpt_hash(c, slot + sizeof *h, (size_t)h->bytes);
}

void uk_checkpoint_seal(unsigned char *slot, uk_checkpoint_header h)
{
    h.magic = UK_CHECKPOINT_MAGIC;
    h.spare = 0;
    h.checksum = checksum(slot, &h);
    memcpy(slot, &h, sizeof h);
}

int uk_checkpoint_pick(const unsigned char *slots, size_t slot_bytes, uint64_t fingerprint, size_t records,
                       const char *path, int *which, uk_checkpoint_header *out)
{
    int best = -1, other_run = 0;
    uk_checkpoint_header h[2];
    for (int k = 0; k < 2; k++) {
        const unsigned char *slot = slots + (size_t)k * slot_bytes;
        if (slot_bytes < sizeof h[k]) continue;
        memcpy(&h[k], slot, sizeof h[k]);
        if (h[k].magic != UK_CHECKPOINT_MAGIC || h[k].bytes > slot_bytes - sizeof h[k] ||
            h[k].checksum != checksum(slot, &h[k]))
            continue; /* never written, or torn */
        if (h[k].fingerprint != fingerprint) {
            other_run = 1;
            continue;
        }
        if (h[k].records > records || h[k].records == 0) continue; /* its records never reached the file */
        if (best < 0 || h[k].step > h[best].step) best = k;
    }
    if (best < 0 && other_run)
        return UK_ERROR(UK_ERR_INPUT, "%s: was written from another mesh, scene or build than this case file: run "
                        "without --resume to start over", path);
    UK_CHECK(best >= 0, UK_ERR_INPUT, "%s: holds no whole checkpoint of this run: run without --resume to start over",
             path);
    *which = best;
    *out = h[best];
    return UK_OK;
}
