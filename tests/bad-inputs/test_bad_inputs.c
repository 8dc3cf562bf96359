/* The bad-input catalogue (issue 9): one folder per failure a user can cause, under
 * tests/bad-inputs/<nn-name>/, with its small input files and an `expect` file (README.md
 * there gives the format). Each case is copied to a fresh temporary folder (the source tree is
 * never written), its setup commands run, then the command under test; the test asserts the
 * exit code (docs/cli.md), that stderr holds every expected piece of the message (the file,
 * the line or field, what was expected), that the program did not crash or hang, and that no
 * file or folder appeared in the case's folder (no partial output, no temporary file) except
 * those the case allows. One cmocka test per case, named after its folder.
 *
 * Oracles: docs/cli.md and docs/errors.md (the exit codes and the message format); the
 * inputs are made so that the fault is the only thing wrong with them. */
#define _XOPEN_SOURCE 700
#include "jt_test.h"

#include <dirent.h>
#include <errno.h>
#include <regex.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define CATALOGUE JT_TESTS_DIR "/bad-inputs"
#define DATA_DIR JT_EXAMPLES_DIR "/../data"
enum { MAX_LINES = 32, MAX_ARGS = 32, MAX_FILES = 256 };

typedef struct bad_case {
    char name[128];
    char run[1024];
    char setup[8][1024];
    int n_setup;
    int exit_code;
    char stderr_has[MAX_LINES][256];
    int n_stderr;
    char regex[8][256];
    int n_regex;
    char allow_new[8][256];
    int n_allow;
    char mkdirs[4][256];
    int n_mkdir;
    char symlinks[4][2][256];
    int n_symlink;
    char chmods[4][256];
    int n_chmod;
    long fsize;  /* > 0: RLIMIT_FSIZE of the command under test (bytes) */
    bool heavy;  /* a run or a flight: skipped when the CLI runs under valgrind */
    char what[256];
} bad_case;

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') {
        s++;
    }
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r')) {
        s[--n] = '\0';
    }
    return s;
}

static void parse_expect(bad_case *c, const char *dir)
{
    char path[700];
    snprintf(path, sizeof path, "%s/expect", dir);
    FILE *fp = fopen(path, "r");
    if (fp == NULL) {
        fail_msg("%s: cannot read: %s", path, strerror(errno));
    }
    c->exit_code = -100;
    char line[1200];
    int lineno = 0;
    while (fgets(line, sizeof line, fp) != NULL) {
        lineno++;
        char *s = trim(line);
        if (s[0] == '#') {
            if (c->what[0] == '\0') {
                snprintf(c->what, sizeof c->what, "%s", trim(s + 1));
            }
            continue;
        }
        if (s[0] == '\0') {
            continue;
        }
        if (strcmp(s, "heavy") == 0) {
            c->heavy = true;
            continue;
        }
        char *colon = strchr(s, ':');
        if (colon == NULL) {
            fail_msg("%s:%d: expected KEY: VALUE, found '%s'", path, lineno, s);
        }
        *colon = '\0';
        const char *key = s;
        char *v = trim(colon + 1);
        if (strcmp(key, "run") == 0) {
            snprintf(c->run, sizeof c->run, "%s", v);
        } else if (strcmp(key, "setup") == 0 && c->n_setup < 8) {
            snprintf(c->setup[c->n_setup++], sizeof c->setup[0], "%s", v);
        } else if (strcmp(key, "exit") == 0) {
            c->exit_code = atoi(v);
        } else if (strcmp(key, "stderr") == 0 && c->n_stderr < MAX_LINES) {
            snprintf(c->stderr_has[c->n_stderr++], sizeof c->stderr_has[0], "%s", v);
        } else if (strcmp(key, "regex") == 0 && c->n_regex < 8) {
            snprintf(c->regex[c->n_regex++], sizeof c->regex[0], "%s", v);
        } else if (strcmp(key, "new") == 0 && c->n_allow < 8) {
            snprintf(c->allow_new[c->n_allow++], sizeof c->allow_new[0], "%s", v);
        } else if (strcmp(key, "mkdir") == 0 && c->n_mkdir < 4) {
            snprintf(c->mkdirs[c->n_mkdir++], sizeof c->mkdirs[0], "%s", v);
        } else if (strcmp(key, "chmod-000") == 0 && c->n_chmod < 4) {
            snprintf(c->chmods[c->n_chmod++], sizeof c->chmods[0], "%s", v);
        } else if (strcmp(key, "symlink") == 0 && c->n_symlink < 4) {
            char *sp = strchr(v, ' ');
            if (sp == NULL) {
                fail_msg("%s:%d: symlink: expected NAME TARGET", path, lineno);
            }
            *sp = '\0';
            snprintf(c->symlinks[c->n_symlink][0], 256, "%s", v);
            snprintf(c->symlinks[c->n_symlink][1], 256, "%s", trim(sp + 1));
            c->n_symlink++;
        } else if (strcmp(key, "fsize") == 0) {
            c->fsize = atol(v);
        } else {
            fail_msg("%s:%d: unknown key '%s'", path, lineno, key);
        }
    }
    fclose(fp);
    if (c->run[0] == '\0' || c->exit_code == -100 || (c->n_stderr == 0 && c->n_regex == 0)) {
        fail_msg("%s: needs run:, exit: and at least one stderr: or regex:", path);
    }
}

/* argv from a command line split on blanks (no quoting), @DATA@ and @EXAMPLES@ replaced. */
static int split_args(char *text, const char **argv, char store[][600])
{
    int n = 0;
    argv[n++] = JT_CLI_PATH;
    for (char *tok = strtok(text, " \t"); tok != NULL && n < MAX_ARGS - 1; tok = strtok(NULL, " \t")) {
        char *a = jt_test_replace_all(tok, "@DATA@", DATA_DIR);
        char *b = jt_test_replace_all(a, "@EXAMPLES@", JT_EXAMPLES_DIR);
        snprintf(store[n], 600, "%s", b);
        free(a);
        free(b);
        argv[n] = store[n];
        n++;
    }
    argv[n] = NULL;
    return n;
}

/* run: fsize > 0 limits the file size; uid >= 0 runs as that user (root only). */
typedef struct run_limits {
    long fsize, uid;
} run_limits;

static void run_cmd(const char *const *argv, const char *cmd, const char *cwd, const char *cap,
                    run_limits lim, int *code, char **err_text)
{
    char out_path[700], err_path[700];
    snprintf(out_path, sizeof out_path, "%s.out", cap);
    snprintf(err_path, sizeof err_path, "%s.err", cap);
    char back[4096];
    assert_non_null(getcwd(back, sizeof back));
    assert_int_equal(chdir(cwd), 0);
    long pid = lim.fsize > 0 ? jt_test_spawn_fsize_limit(argv, out_path, err_path, NULL,
                                                         lim.fsize)
               : lim.uid >= 0 ? jt_test_spawn_as(argv, out_path, err_path, NULL, lim.uid)
                              : jt_test_spawn(argv, out_path, err_path, NULL);
    assert_int_equal(chdir(back), 0);
    assert_true(pid > 0);
    /* a hang is a failure too: 300 s natively is 100 times what any case needs */
    int status = 0, waited_ms = 0;
    int limit_ms = getenv("JT_TEST_CLI_VALGRIND") != NULL ? 3000 * 1000 : 300 * 1000;
    while (waitpid((pid_t)pid, &status, WNOHANG) == 0) {
        if (waited_ms > limit_ms) {
            kill((pid_t)pid, SIGKILL);
            waitpid((pid_t)pid, &status, 0);
            fail_msg("'%s' did not finish within %d s: a hang", cmd, limit_ms / 1000);
        }
        nanosleep(&(struct timespec){0, 5 * 1000 * 1000}, NULL);
        waited_ms += 5;
    }
    *err_text = jt_test_read_file(err_path);
    assert_non_null(*err_text);
    if (WIFSIGNALED(status)) {
        fail_msg("'%s' crashed (signal %d); stderr:\n%s", cmd, WTERMSIG(status), *err_text);
    }
    *code = WEXITSTATUS(status);
    if (lim.fsize > 0 && *code > 128) { /* the limited spawn's report of a signal */
        fail_msg("'%s' crashed (signal %d); stderr:\n%s", cmd, *code - 128, *err_text);
    }
    unlink(out_path);
    unlink(err_path);
}

/* Every file and folder under dir, as paths relative to it, sorted. */
typedef struct listing {
    char names[MAX_FILES][256];
    int n;
} listing;

static void list_tree(const char *dir, const char *rel, listing *l)
{
    char path[1024];
    snprintf(path, sizeof path, "%s%s%s", dir, rel[0] ? "/" : "", rel);
    DIR *d = opendir(path);
    if (d == NULL) {
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0 || l->n == MAX_FILES) {
            continue;
        }
        char sub[256];
        snprintf(sub, sizeof sub, "%s%s%s", rel, rel[0] ? "/" : "", e->d_name);
        snprintf(l->names[l->n++], sizeof l->names[0], "%s", sub);
        char full[1300];
        snprintf(full, sizeof full, "%s/%s", dir, sub);
        struct stat st;
        if (lstat(full, &st) == 0 && S_ISDIR(st.st_mode)) {
            list_tree(dir, sub, l);
        }
    }
    closedir(d);
}

static bool listed(const listing *l, const char *name)
{
    for (int i = 0; i < l->n; i++) {
        if (strcmp(l->names[i], name) == 0) {
            return true;
        }
    }
    return false;
}

/* @DATA@ and @EXAMPLES@ in the case's text files become the repository's folders. */
static void substitute_files(const char *dir)
{
    listing l = {0};
    list_tree(dir, "", &l);
    for (int i = 0; i < l.n; i++) {
        const char *ext = strrchr(l.names[i], '.');
        if (ext == NULL || (strcmp(ext, ".yaml") != 0 && strcmp(ext, ".csv") != 0)) {
            continue;
        }
        char path[1300];
        snprintf(path, sizeof path, "%s/%s", dir, l.names[i]);
        char *text = jt_test_read_file(path);
        if (text == NULL || (strstr(text, "@DATA@") == NULL && strstr(text, "@EXAMPLES@") == NULL)) {
            free(text);
            continue;
        }
        char *a = jt_test_replace_all(text, "@DATA@", DATA_DIR);
        char *b = jt_test_replace_all(a, "@EXAMPLES@", JT_EXAMPLES_DIR);
        jt_test_write_file(path, b);
        free(text);
        free(a);
        free(b);
    }
}

static void copy_tree(const char *from, const char *to)
{
    char cmd_from[700];
    snprintf(cmd_from, sizeof cmd_from, "%s/.", from);
    const char *argv[] = {"/bin/cp", "-R", cmd_from, to, NULL};
    jt_test_output r = jt_test_run_output(argv);
    if (r.code != 0) {
        fail_msg("cp -R %s %s: %s", from, to, r.err);
    }
    jt_test_output_free(&r);
}

static void run_case(void **state)
{
    bad_case *c = *state;
    char src[700];
    snprintf(src, sizeof src, "%s/%s", CATALOGUE, c->name);
    parse_expect(c, src);
    printf("%s: %s\n", c->name, c->what);
    if (c->heavy && getenv("JT_TEST_CLI_VALGRIND") != NULL) {
        printf("  skipped under valgrind (heavy)\n");
        skip();
    }
    /* root reads any file whatever its mode: the command then runs as nobody, who needs to
       pass through the test's folders */
    long uid = c->n_chmod > 0 && geteuid() == 0 ? JT_TEST_NOBODY : -1;
    if (uid >= 0) {
        assert_int_equal(chmod(jt_test_tmpdir(), 0711), 0);
    }
    char dir[700], cap[760];
    snprintf(dir, sizeof dir, "%s/%s", jt_test_tmpdir(), c->name);
    assert_int_equal(mkdir(dir, 0777), 0);
    snprintf(cap, sizeof cap, "%s/%s", jt_test_tmpdir(), c->name); /* beside the folder */
    copy_tree(src, dir);
    substitute_files(dir);
    for (int i = 0; i < c->n_mkdir; i++) {
        char p[1000];
        snprintf(p, sizeof p, "%s/%s", dir, c->mkdirs[i]);
        assert_int_equal(mkdir(p, 0777), 0);
    }
    for (int i = 0; i < c->n_symlink; i++) {
        char p[1000];
        snprintf(p, sizeof p, "%s/%s", dir, c->symlinks[i][0]);
        assert_int_equal(symlink(c->symlinks[i][1], p), 0);
    }
    for (int i = 0; i < c->n_chmod; i++) {
        char p[1000];
        snprintf(p, sizeof p, "%s/%s", dir, c->chmods[i]);
        assert_int_equal(chmod(p, 0), 0);
    }
    static char store[MAX_ARGS][600];
    const char *argv[MAX_ARGS];
    for (int i = 0; i < c->n_setup; i++) {
        char text[1024];
        snprintf(text, sizeof text, "%s", c->setup[i]);
        split_args(text, argv, store);
        int code = 0;
        char *err = NULL;
        run_cmd(argv, c->setup[i], dir, cap, (run_limits){0, -1}, &code, &err);
        if (code != 0) {
            fail_msg("%s: setup 'jettison %s' exited %d:\n%s", c->name, c->setup[i], code, err);
        }
        free(err);
    }
    listing before = {0};
    list_tree(dir, "", &before);
    char text[1024];
    snprintf(text, sizeof text, "%s", c->run);
    split_args(text, argv, store);
    int code = 0;
    char *err = NULL;
    run_cmd(argv, c->run, dir, cap, (run_limits){c->fsize, uid}, &code, &err);
    if (uid >= 0 && code == JT_TEST_SPAWN_UNREACHABLE) {
        printf("  skipped: as root the command runs as nobody, who cannot reach the program or "
               "the case's folder here (a parent folder closed to others)\n");
        free(err);
        skip();
    }
    printf("  jettison %s%s -> exit %d\n  %s", c->run, c->fsize > 0 ? " (file size limit)" : "",
           code, err);
    if (code != c->exit_code) {
        fail_msg("%s: exit %d, expected %d; stderr:\n%s", c->name, code, c->exit_code, err);
    }
    for (int i = 0; i < c->n_stderr; i++) {
        char *want = jt_test_replace_all(c->stderr_has[i], "@DATA@", DATA_DIR);
        if (strstr(err, want) == NULL) {
            fail_msg("%s: stderr lacks '%s':\n%s", c->name, want, err);
        }
        free(want);
    }
    for (int i = 0; i < c->n_regex; i++) {
        regex_t re;
        assert_int_equal(regcomp(&re, c->regex[i], REG_EXTENDED | REG_NOSUB), 0);
        int m = regexec(&re, err, 0, NULL, 0);
        regfree(&re);
        if (m != 0) {
            fail_msg("%s: stderr does not match /%s/:\n%s", c->name, c->regex[i], err);
        }
    }
    /* nothing new in the folder: no partial output, no temporary file */
    listing after = {0};
    list_tree(dir, "", &after);
    for (int i = 0; i < after.n; i++) {
        bool allowed = listed(&before, after.names[i]);
        for (int k = 0; k < c->n_allow && !allowed; k++) {
            allowed = strcmp(after.names[i], c->allow_new[k]) == 0;
        }
        if (!allowed) {
            fail_msg("%s: the failed command left '%s' behind (a partial output or a temporary "
                     "file)",
                     c->name, after.names[i]);
        }
    }
    free(err);
    for (int i = 0; i < c->n_chmod; i++) {
        char p[1000];
        snprintf(p, sizeof p, "%s/%s", dir, c->chmods[i]);
        (void)chmod(p, 0644); /* so that the folder can be removed */
    }
}

static int by_name(const void *a, const void *b)
{
    return strcmp(((const bad_case *)a)->name, ((const bad_case *)b)->name);
}

int main(void)
{
    DIR *d = opendir(CATALOGUE);
    if (d == NULL) {
        fprintf(stderr, "cannot open %s: %s\n", CATALOGUE, strerror(errno));
        return 1;
    }
    static bad_case cases[200];
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 200) {
        char p[700];
        snprintf(p, sizeof p, "%s/%s/expect", CATALOGUE, e->d_name);
        if (e->d_name[0] != '.' && access(p, R_OK) == 0) {
            snprintf(cases[n++].name, sizeof cases[0].name, "%s", e->d_name);
        }
    }
    closedir(d);
    qsort(cases, (size_t)n, sizeof cases[0], by_name);
    struct CMUnitTest *tests = calloc((size_t)n, sizeof *tests);
    if (tests == NULL) {
        return 1;
    }
    for (int i = 0; i < n; i++) {
        tests[i] = (struct CMUnitTest){cases[i].name, run_case, NULL, NULL, &cases[i]};
    }
    int rc = _cmocka_run_group_tests("bad_inputs", tests, (size_t)n, jt_test_tmpdir_setup,
                                     jt_test_tmpdir_teardown);
    free(tests);
    return rc;
}
