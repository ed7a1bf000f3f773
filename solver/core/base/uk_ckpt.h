/* uk_ckpt — a model's raw state as one stream of bytes, for checkpoints.
 *
 * A model writes one function that names every piece of its state in order
 * (uk_ckpt_bytes, uk_ckpt_doubles, ...); the same function saves (the stream
 * is filled, or only measured when it has no buffer) and restores (the stream
 * is read back in the same order), so the two cannot drift apart.  Values are
 * the machine's raw bytes: a checkpoint resumes on the build that wrote it. */
#ifndef UK_CKPT_H
#define UK_CKPT_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    int restore;        /* 0: save into buf (NULL: only measure), 1: restore from buf */
    unsigned char *buf;
    size_t cap;         /* bytes of buf */
    size_t pos;         /* bytes saved or restored so far */
} uk_ckpt;

/* Stream n bytes at p (saved into or restored from the stream).  An error
 * when the stream's buffer is too short. */
int uk_ckpt_bytes(uk_ckpt *c, void *p, size_t n);

static inline int uk_ckpt_doubles(uk_ckpt *c, double *p, size_t n) { return uk_ckpt_bytes(c, p, n * sizeof *p); }

/* Room for n more bytes that the state may take later (a list that grows
 * up to its capacity): counted when measuring, nothing otherwise. */
static inline void uk_ckpt_reserve(uk_ckpt *c, size_t n)
{
    if (!c->restore && !c->buf) c->pos += n;
}

/* A count, as 64 bits whatever size_t is. */
int uk_ckpt_size(uk_ckpt *c, size_t *n);

/* FNV-1a, 64 bits, of n bytes continuing from h (start with UK_CKPT_HASH0). */
#define UK_CKPT_HASH0 UINT64_C(0xcbf29ce484222325)
uint64_t uk_ckpt_hash(uint64_t h, const void *p, size_t n);

#endif
