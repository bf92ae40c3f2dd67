/* text.c -- see text.h. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

#include "fileutil.h"
#include "text.h"

static void sb_reserve(struct strbuf *b, size_t more)
{
    if (b->len + more + 1 <= b->cap)
        return;
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + more + 1)
        cap *= 2;
    char *s = realloc(b->s, cap);
    if (!s) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    b->s = s;
    b->cap = cap;
}

void sb_add(struct strbuf *b, const char *text)
{
    size_t n = strlen(text);
    sb_reserve(b, n);
    memcpy(b->s + b->len, text, n + 1);
    b->len += n;
}

void sb_printf(struct strbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    va_list ap2;
    va_copy(ap2, ap);
    int need = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (need >= 0) {
        sb_reserve(b, (size_t)need);
        vsnprintf(b->s + b->len, (size_t)need + 1, fmt, ap2);
        b->len += (size_t)need;
    }
    va_end(ap2);
}

char *sb_take(struct strbuf *b)
{
    if (!b->s)
        sb_reserve(b, 0), b->s[0] = '\0';
    char *s = b->s;
    b->s = NULL;
    b->len = b->cap = 0;
    return s;
}

void sb_free(struct strbuf *b)
{
    free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
}

int sb_write_file(const struct strbuf *b, const char *path)
{
    return file_write_atomic(path, b->s ? b->s : "", b->len);
}

int sb_same_as_file(const struct strbuf *b, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    int same = 1;
    size_t off = 0;
    char buf[65536];
    size_t k;
    while (same && (k = fread(buf, 1, sizeof buf, f)) > 0) {
        if (off + k > b->len || memcmp(buf, b->s + off, k) != 0)
            same = 0;
        off += k;
    }
    fclose(f);
    return same && off == b->len;
}

char *read_file_from(const char *path, long long from, size_t max)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    long long size = fseeko(f, 0, SEEK_END) == 0 ? (long long)ftello(f) : -1;
    if (size < 0) {
        fclose(f);
        return NULL;
    }
    if (from < 0 || from > size)
        from = size;
    if ((unsigned long long)(size - from) > max)
        from = size - (long long)max;
    if (fseeko(f, (off_t)from, SEEK_SET) != 0) {
        fclose(f);
        return NULL;
    }
    size_t want = (size_t)(size - from);
    char *buf = malloc(want + 1);
    if (!buf) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    size_t got = fread(buf, 1, want, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return NULL;
    }
    buf[got] = '\0';
    return buf;
}

void fmt_double(double v, char *buf, size_t n)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}
