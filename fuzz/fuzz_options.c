/* fuzz_options.c: libFuzzer target for the command line (main.c compiled with main renamed). */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <fcntl.h>
#include <getopt.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define FUZZ_MAX_ARGS   64 /* arguments taken from one input */
#define FUZZ_MAX_DIGITS 4  /* longest run of digits allowed: bounds --points and sizes */

int tfgen_main(int argc, char **argv); /* src/cli/main.c, built with -Dmain=tfgen_main */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char scratch[64];

static void clean_scratch(void);

/* Empties and removes the scratch directory when the fuzzer exits. */
static void remove_scratch(void)
{
    clean_scratch();
    if (chdir("/") == 0)
        (void)rmdir(scratch);
}

/* Runs every input in a private empty directory with standard output on
 * /dev/null, so that -o, --figures and the like write nowhere that matters. */
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    int fd;

    (void)argc;
    (void)argv;
    snprintf(scratch, sizeof scratch, "/tmp/tfgen-fuzz-XXXXXX");
    if (mkdtemp(scratch) == NULL || chdir(scratch) != 0)
        abort();
    atexit(remove_scratch);
    fd = open("/dev/null", O_WRONLY);
    if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0)
        abort();
    close(fd);
    return 0;
}

/* Removes what a run wrote into the scratch directory (one level). */
static void clean_scratch(void)
{
    DIR *d = opendir(".");
    struct dirent *e;

    if (d == NULL)
        return;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        if (unlink(e->d_name) != 0) {
            /* A directory (--figures DIR): empty it, then remove it. */
            DIR *sub = opendir(e->d_name);
            struct dirent *f;
            char path[600];

            if (sub != NULL) {
                while ((f = readdir(sub)) != NULL) {
                    snprintf(path, sizeof path, "%s/%s", e->d_name, f->d_name);
                    (void)unlink(path);
                }
                closedir(sub);
            }
            (void)rmdir(e->d_name);
        }
    }
    closedir(d);
}

/*
 * The input is the argument list, one argument a line ('\n'), after an
 * implicit argv[0].  Inputs are skipped (not run) when they hold a NUL byte
 * (no argument can), a '/' (no path outside the scratch directory, no
 * device), or a run of more than FUZZ_MAX_DIGITS digits (a grid of 10^8
 * points is a documented, allowed request, but not one to make a thousand
 * times a second).
 */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *buf, *argv[FUZZ_MAX_ARGS + 2], *s;
    char *dummy[] = {"tfgen", NULL};
    int argc = 0;
    size_t i, digits = 0;

    for (i = 0; i < size; i++) {
        if (data[i] == '\0' || data[i] == '/')
            return 0;
        digits = (data[i] >= '0' && data[i] <= '9') ? digits + 1 : 0;
        if (digits > FUZZ_MAX_DIGITS)
            return 0;
    }
    buf = malloc(size + 1);
    if (buf == NULL)
        return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    argv[argc++] = "tfgen";
    for (s = buf; argc <= FUZZ_MAX_ARGS;) {
        char *nl = strchr(s, '\n');

        argv[argc++] = s;
        if (nl == NULL)
            break;
        *nl = '\0';
        s = nl + 1;
    }
    argv[argc] = NULL;
    /* Full reset of glibc's getopt (optind = 0), which an earlier run may
     * have left inside an argument of a freed argv; main.c sets optind = 1. */
    optind = 0;
    (void)getopt(1, dummy, "");
    (void)tfgen_main(argc, argv);
    clearerr(stdout);
    clean_scratch();
    free(buf);
    return 0;
}
