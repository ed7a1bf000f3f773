#include "uk_ckpt.h"

#include <string.h>

#include "uk_error.h"

int uk_ckpt_bytes(uk_ckpt *c, void *p, size_t n)
{
    if (n == 0) return UK_OK;
    if (c->restore || c->buf)
        UK_CHECK(c->pos + n <= c->cap, UK_ERR_INPUT, "checkpoint: the state needs more than the %zu bytes stored",
                 c->cap);
    if (c->restore) memcpy(p, c->buf + c->pos, n);
    else if (c->buf) memcpy(c->buf + c->pos, p, n);
    c->pos += n;
    return UK_OK;
}

int uk_ckpt_size(uk_ckpt *c, size_t *n)
{
    uint64_t v = (uint64_t)*n;
    UK_CALL(uk_ckpt_bytes(c, &v, sizeof v));
    UK_CHECK(v <= SIZE_MAX, UK_ERR_INPUT, "checkpoint: a count of %llu does not fit", (unsigned long long)v);
    *n = (size_t)v;
    return UK_OK;
}

uint64_t uk_ckpt_hash(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}
