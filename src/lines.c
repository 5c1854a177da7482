/* lines.c — buffered line and byte input for the profile readers. */
#include "lines.h"
#include "interrupt.h"
#include <errno.h>
#include <stdlib.h>
#include <string.h>

void lr_init(LineReader *lr, FILE *f, const char *path)
{
    lr->f = f;
    lr->path = path;
    lr->buf = NULL;
    lr->size = lr->beg = lr->end = 0;
    lr->lineno = 0;
    lr->off = 0;
    lr->eof = 0;
}

void lr_free(LineReader *lr)
{
    free(lr->buf);
    lr->buf = NULL;
    lr->size = lr->beg = lr->end = 0;
}

/* keep the unread bytes, make room for at least 64 KiB more and read; 0 or
 * -1 with err */
static int refill(LineReader *lr, char *err, size_t errlen)
{
    size_t n = lr->end - lr->beg;
    if (lr->beg > 0) {
        memmove(lr->buf, lr->buf + lr->beg, n);
        lr->beg = 0;
        lr->end = n;
    }
    if (lr->size - lr->end < 65536 + 1) {
        size_t want = lr->size ? 2 * lr->size : 65536 + 1;
        if (want < lr->end + 65536 + 1) want = lr->end + 65536 + 1;
        char *b = realloc(lr->buf, want);
        if (!b) { snprintf(err, errlen, "%s:%ld: out of memory", lr->path, lr->lineno + 1); return -1; }
        lr->buf = b;
        lr->size = want;
    }
    /* one byte always stays free for the terminating NUL of a last line
     * without '\n' */
    size_t got = fread(lr->buf + lr->end, 1, lr->size - lr->end - 1, lr->f);
    lr->end += got;
    if (got == 0) {
        if (ferror(lr->f)) {
            snprintf(err, errlen, "%s:%ld: read error: %s", lr->path, lr->lineno + 1, strerror(errno));
            return -1;
        }
        lr->eof = 1;
    }
    return 0;
}

int lr_next(LineReader *lr, char **line, char *err, size_t errlen)
{
    size_t scanned = 0;   /* bytes after beg known to hold no '\n' */
    for (;;) {
        char *p = lr->buf ? lr->buf + lr->beg : NULL;
        size_t n = lr->end - lr->beg;
        char *nl = n > scanned ? memchr(p + scanned, '\n', n - scanned) : NULL;
        size_t len = nl ? (size_t)(nl - p) : n;
        if (len > LINES_MAX) {
            snprintf(err, errlen, "%s:%ld: line longer than %u bytes (not a profile?)", lr->path, lr->lineno + 1, LINES_MAX);
            return -1;
        }
        if (nl || (lr->eof && n > 0)) {
            lr->lineno++;
            if ((lr->lineno & 0xffff) == 0 && vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); return -1; }
            if (memchr(p, 0, len)) {
                snprintf(err, errlen, "%s:%ld: NUL byte (not a text file?)", lr->path, lr->lineno);
                return -1;
            }
            p[len] = 0;     /* at EOF the buffer has room: see refill */
            size_t used = nl ? len + 1 : len;
            lr->beg += used;
            lr->off += (long long)used;
            *line = p;
            return 1;
        }
        if (lr->eof) return 0;
        scanned = n;
        if (refill(lr, err, errlen) != 0) return -1;
    }
}

long lr_read(LineReader *lr, void *dst, size_t n, char *err, size_t errlen)
{
    size_t got = 0;
    char *d = dst;
    while (got < n) {
        size_t have = lr->end - lr->beg;
        if (have == 0) {
            if (lr->eof) break;
            if (vrsh_interrupted()) { snprintf(err, errlen, "interrupted"); return -1; }
            if (refill(lr, err, errlen) != 0) return -1;
            continue;
        }
        size_t k = have < n - got ? have : n - got;
        memcpy(d + got, lr->buf + lr->beg, k);
        lr->beg += k;
        lr->off += (long long)k;
        got += k;
    }
    return (long)got;
}
