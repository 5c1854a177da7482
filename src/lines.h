/* lines.h — the input of the profile readers (CSV, ERD, CRG): lines from
 * one growing buffer refilled with fread, each capped at 1 MiB (a file with
 * no line break fails fast instead of being read whole), a NUL byte an
 * error; raw bytes after a text header (binary CRG data).  Plain C. */
#ifndef VRSH_LINES_H
#define VRSH_LINES_H
#include <stddef.h>
#include <stdio.h>

#define LINES_MAX (1u << 20)

typedef struct LineReader {
    FILE *f;
    const char *path;          /* for messages */
    char *buf;
    size_t size, beg, end;     /* unread bytes are buf[beg..end) */
    long lineno;               /* of the last line returned */
    long long off;             /* file offset of buf[beg] */
    int eof;
} LineReader;

void lr_init(LineReader *lr, FILE *f, const char *path);
void lr_free(LineReader *lr);

/* The next line, NUL-terminated, its '\n' (if any) replaced by the NUL, in
 * *line (valid until the next call); 1 for a line, 0 at the end of the
 * file, -1 with err filled ("PATH:LINE: line longer than ...", a NUL byte,
 * a read error, out of memory, "interrupted"). */
int lr_next(LineReader *lr, char **line, char *err, size_t errlen);

/* Up to n raw bytes following the last line returned, into dst; returns
 * the count (less than n only at the end of the file), -1 with err on a
 * read error or an interrupt. */
long lr_read(LineReader *lr, void *dst, size_t n, char *err, size_t errlen);

#endif
