/*
 * check_images [--size WxH] [--frames N] FILE... -- the pictures dfsph-post writes
 * are what they claim to be.
 *
 * For each FILE: a PNG (its 8-byte signature, then the IHDR chunk: width and height)
 * or a GIF (GIF87a/GIF89a, the logical screen's width and height, and its images
 * counted by walking every block to the trailer, so a truncated file fails). Prints
 * one line per file; fails (exit 1) on a file that is neither, is cut short, or
 * differs from --size (every file) or --frames (the images of a GIF; a PNG has one).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned char *read_file(const char *path, long *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    *len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)(*len > 0 ? *len : 1));
    if (b && fread(b, 1, (size_t)*len, f) != (size_t)*len) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

/* skip GIF data sub-blocks from *p; 0 or -1 if the file ends first */
static int gif_skip_subblocks(const unsigned char *b, long len, long *p)
{
    while (*p < len) {
        int k = b[(*p)++];
        if (k == 0)
            return 0;
        *p += k;
    }
    return -1;
}

/* images of a GIF, or -1 if damaged/cut short */
static int gif_images(const unsigned char *b, long len)
{
    long p = 13;
    if (b[10] & 0x80)
        p += 3L << ((b[10] & 7) + 1); /* global colour table */
    int images = 0;
    while (p < len) {
        int tag = b[p++];
        if (tag == 0x3B)
            return images;
        if (tag == 0x21) { /* extension: label, sub-blocks */
            p++;
            if (gif_skip_subblocks(b, len, &p))
                return -1;
        } else if (tag == 0x2C) { /* image: descriptor, local colour table, LZW size, data */
            if (p + 9 > len)
                return -1;
            int flags = b[p + 8];
            p += 9;
            if (flags & 0x80)
                p += 3L << ((flags & 7) + 1);
            p++;
            if (gif_skip_subblocks(b, len, &p))
                return -1;
            images++;
        } else {
            return -1;
        }
    }
    return -1; /* no trailer */
}

int main(int argc, char **argv)
{
    long want_w = -1, want_h = -1, want_frames = -1;
    int a = 1, bad = 0, files = 0;
    for (; a < argc && strncmp(argv[a], "--", 2) == 0; a++) {
        if (strcmp(argv[a], "--size") == 0 && a + 1 < argc && sscanf(argv[a + 1], "%ldx%ld", &want_w, &want_h) == 2)
            a++;
        else if (strcmp(argv[a], "--frames") == 0 && a + 1 < argc)
            want_frames = strtol(argv[++a], NULL, 10);
        else
            break;
    }
    if (a >= argc) {
        fprintf(stderr, "usage: check_images [--size WxH] [--frames N] FILE...\n");
        return 2;
    }
    for (; a < argc; a++, files++) {
        long len = 0, w = -1, h = -1, frames = -1;
        unsigned char *b = read_file(argv[a], &len);
        const char *type = "neither PNG nor GIF";
        if (!b) {
            type = "cannot be read";
        } else if (len >= 24 && memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0 && memcmp(b + 12, "IHDR", 4) == 0) {
            type = "png";
            w = (long)b[16] << 24 | (long)b[17] << 16 | (long)b[18] << 8 | b[19];
            h = (long)b[20] << 24 | (long)b[21] << 16 | (long)b[22] << 8 | b[23];
            frames = 1;
        } else if (len >= 13 && (memcmp(b, "GIF89a", 6) == 0 || memcmp(b, "GIF87a", 6) == 0)) {
            type = "gif";
            w = b[6] | b[7] << 8;
            h = b[8] | b[9] << 8;
            frames = gif_images(b, len);
            if (frames < 0)
                type = "gif, damaged or cut short";
        }
        int ok = w > 0 && h > 0 && frames > 0 && (want_w < 0 || (w == want_w && h == want_h)) &&
                 (want_frames < 0 || frames == want_frames);
        printf("  %s: %s %ld x %ld, %ld image%s  %s\n", argv[a], type, w, h, frames, frames == 1 ? "" : "s",
               ok ? "ok" : "FAIL");
        bad += !ok;
        free(b);
    }
    printf("check_images: %d file%s, %d failed\n", files, files == 1 ? "" : "s", bad);
    return bad ? 1 : 0;
}
