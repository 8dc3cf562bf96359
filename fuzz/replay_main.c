/* The replay driver of normal builds (fuzz/README.md): without libFuzzer, a fuzz target's
 * LLVMFuzzerTestOneInput runs once on every file of the folders (or on the files) named on the
 * command line, in name order, so the seed corpus and every crash input kept in
 * fuzz/regressions/ run in each CI pass (Release, ASan + UBSan, valgrind). A folder that does not
 * exist counts as empty (git keeps no empty folders); names starting with '.' are skipped.
 * Exits 0 when every input returned (a crash is the failure), 2 on a bad command line or an
 * unreadable file. */
#define _POSIX_C_SOURCE 200809L

#include "fuzz_util.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "replay: cannot open %s: %s\n", path, strerror(errno));
        return 2;
    }
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    size_t got;
    while (buf != NULL && (got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            uint8_t *grown = realloc(buf, 2 * cap);
            if (grown == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = grown;
            cap *= 2;
        }
    }
    int bad = ferror(f);
    fclose(f);
    if (buf == NULL || bad) {
        fprintf(stderr, "replay: cannot read %s\n", path);
        free(buf);
        return 2;
    }
    /* an exact-size copy, so that AddressSanitizer sees a read past the input's end */
    uint8_t *exact = malloc(n > 0 ? n : 1);
    if (exact == NULL) {
        free(buf);
        return 2;
    }
    memcpy(exact, buf, n);
    free(buf);
    LLVMFuzzerTestOneInput(exact, n);
    free(exact);
    return 0;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_dir(const char *dir, int *count)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        return errno == ENOENT ? 0 : 2;
    }
    char **names = NULL;
    int n = 0, cap = 0, rc = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') {
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 32;
            char **grown = realloc(names, (size_t)cap * sizeof *grown);
            if (grown == NULL) {
                rc = 2;
                break;
            }
            names = grown;
        }
        size_t len = strlen(dir) + strlen(e->d_name) + 2;
        names[n] = malloc(len);
        if (names[n] == NULL) {
            rc = 2;
            break;
        }
        snprintf(names[n], len, "%s/%s", dir, e->d_name);
        n++;
    }
    closedir(d);
    if (n > 1) {
        qsort(names, (size_t)n, sizeof *names, by_name);
    }
    for (int i = 0; i < n; i++) {
        struct stat sb;
        if (rc == 0 && stat(names[i], &sb) == 0 && S_ISREG(sb.st_mode)) {
            rc = run_file(names[i]);
            (*count)++;
        }
        free(names[i]);
    }
    free(names);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s DIR|FILE...\n", argv[0]);
        return 2;
    }
    int count = 0;
    for (int i = 1; i < argc; i++) {
        struct stat sb;
        int rc = 0;
        if (stat(argv[i], &sb) == 0 && S_ISREG(sb.st_mode)) {
            rc = run_file(argv[i]);
            count++;
        } else {
            rc = run_dir(argv[i], &count);
        }
        if (rc != 0) {
            fprintf(stderr, "replay: failed on %s\n", argv[i]);
            return rc;
        }
    }
    printf("replay: %d inputs, no crash\n", count);
    return 0;
}
