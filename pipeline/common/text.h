/*
 * text.h -- what dfsph-sweep and dfsph-post both build text with: a growing
 * buffer, written atomically (solver/fileutil.h) or compared with a file, and the
 * shortest decimal form of a double that reads back to it.
 */
#ifndef DFSPH_TEXT_H
#define DFSPH_TEXT_H

#include <stddef.h>

/* A NUL-terminated text that grows; {0} is an empty one. Allocation failures end
 * the program (exit 1), as every allocation of the pipeline does. */
struct strbuf {
    char *s;
    size_t len, cap;
};
void sb_add(struct strbuf *b, const char *text);
void sb_printf(struct strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The text (malloc'd, "" when empty); the buffer is empty again. */
char *sb_take(struct strbuf *b);
void sb_free(struct strbuf *b);
/* Write the buffer to path atomically (file_write_atomic). 0 or -1. */
int sb_write_file(const struct strbuf *b, const char *path);
/* 1 if the file at path holds exactly the buffer's bytes. */
int sb_same_as_file(const struct strbuf *b, const char *path);

/* A text file (malloc'd, NUL-terminated) from byte offset `from` (past its end:
 * empty), at most `max` bytes from its end; NULL if unreadable. */
char *read_file_from(const char *path, long long from, size_t max);

/* The shortest %g form, from 15 to 17 significant digits, that reads back to v
 * (100 prints as 100, 0.05 as 0.05). */
void fmt_double(double v, char *buf, size_t n);

#endif
