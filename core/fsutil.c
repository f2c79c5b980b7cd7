/* fsutil.c — atomic outputs: write under a temporary name beside the
 * target, rename into place (ARCHITECTURE.md "Conventions": an existing
 * output is never overwritten without --force). A reader sees the old output
 * or the whole new one, never a part, and a program that fails or is killed
 * leaves no partial output.
 *
 * Durability against a power cut (fsync of every file and folder before and
 * after the rename) is asked for with SNOWRIDE_FSYNC=1 in the environment:
 * on the reference VM each fsync costs 2-10 ms, which was 25 ms of a 35 ms
 * `snowride-sim run` and is paid hundreds of times by a pipeline, for outputs
 * that a re-run recreates. Off by default, as in most build and analysis
 * tools; docs/formats.md says so. */
#include "snowride/fsutil.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- failure injection (tests only) ---- */
static int fail_countdown = -1;

void sr_fs_fail_after(int n) { fail_countdown = n; }

bool sr_fs_injected_failure(void)
{
    if (fail_countdown < 0)
        return false;
    if (fail_countdown == 0) {
        fail_countdown = -1;
        return true;
    }
    fail_countdown--;
    return false;
}

/* ---- helpers ---- */
bool sr_path_exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

bool sr_path_is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

char *sr_path_join(char *buf, size_t size, const char *a, const char *b)
{
    size_t la = strlen(a);
    int n;
    if (la && a[la - 1] == '/')
        n = snprintf(buf, size, "%s%s", a, b);
    else
        n = snprintf(buf, size, "%s/%s", a, b);
    return (n < 0 || (size_t)n >= size) ? NULL : buf;
}

sr_status sr_mkdirs(const char *path, sr_error *err)
{
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s", path) >= (int)sizeof tmp)
        return sr_error_set(err, SR_E_INVALID, path, -1, -1, "path too long");
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
            return sr_error_set(err, SR_E_IO, tmp, -1, -1, "cannot create folder: %s", strerror(errno));
        *p = '/';
    }
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
        return sr_error_set(err, SR_E_IO, tmp, -1, -1, "cannot create folder: %s", strerror(errno));
    if (!sr_path_is_dir(tmp))
        return sr_error_set(err, SR_E_IO, tmp, -1, -1, "exists and is not a folder");
    return SR_OK;
}

sr_status sr_remove_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return errno == ENOENT ? SR_OK : SR_E_IO;
    if (!S_ISDIR(st.st_mode))
        return unlink(path) == 0 ? SR_OK : SR_E_IO;
    DIR *d = opendir(path);
    if (!d)
        return SR_E_IO;
    struct dirent *e;
    sr_status s = SR_OK;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char child[4096];
        if (!sr_path_join(child, sizeof child, path, e->d_name)) {
            s = SR_E_IO;
            continue;
        }
        if (sr_remove_tree(child) != SR_OK)
            s = SR_E_IO;
    }
    closedir(d);
    if (rmdir(path) != 0)
        s = SR_E_IO;
    return s;
}

sr_status sr_read_file(const char *path, char **data, size_t *size, sr_error *err)
{
    *data = NULL;
    if (size)
        *size = 0;
    struct stat st;
    if (stat(path, &st) != 0)
        return sr_error_set(err, SR_E_NOTFOUND, path, -1, -1, "cannot open: %s", strerror(errno));
    if (S_ISDIR(st.st_mode))
        return sr_error_set(err, SR_E_IO, path, -1, -1, "is a folder, expected a file");
    FILE *f = fopen(path, "rb");
    if (!f)
        return sr_error_set(err, SR_E_IO, path, -1, -1, "cannot open: %s", strerror(errno));
    size_t cap = st.st_size > 0 ? (size_t)st.st_size + 1 : 4096, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(f);
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "cannot allocate %zu bytes", cap);
    }
    for (;;) {
        if (n + 1 >= cap) {
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                fclose(f);
                return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory reading");
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return sr_error_set(err, SR_E_IO, path, (int64_t)n, -1, "read error");
    }
    buf[n] = '\0';
    *data = buf;
    if (size)
        *size = n;
    return SR_OK;
}

/* Temporary sibling name "<dir>/.<base>.tmp.<pid>.<k>". */
static int tmp_sibling(char *buf, size_t size, const char *path)
{
    static unsigned counter = 0;
    char copy1[4096], copy2[4096];
    snprintf(copy1, sizeof copy1, "%s", path);
    snprintf(copy2, sizeof copy2, "%s", path);
    const char *dir = dirname(copy1);
    const char *base = basename(copy2);
    int n = snprintf(buf, size, "%s/.%s.tmp.%ld.%u", dir, base, (long)getpid(), counter++);
    return (n > 0 && (size_t)n < size) ? 0 : -1;
}

/* SNOWRIDE_FSYNC=1 (or yes/true): fsync outputs before and after the rename. */
static bool durable(void)
{
    const char *e = getenv("SNOWRIDE_FSYNC"); /* read each time: cheap beside the I/O, no shared state */
    return e && (!strcmp(e, "1") || !strcasecmp(e, "yes") || !strcasecmp(e, "true"));
}

static void fsync_parent(const char *path)
{
    if (!durable())
        return;
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", path);
    int fd = open(dirname(copy), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* ---- one file ---- */
struct sr_afile {
    FILE *f;
    char path[4096];
    char tmp[4200];
};

sr_status sr_afile_open(const char *path, bool force, sr_afile **out, sr_error *err)
{
    *out = NULL;
    if (!force && sr_path_exists(path))
        return sr_error_set(err, SR_E_EXISTS, path, -1, -1, "output exists");
    if (sr_path_is_dir(path))
        return sr_error_set(err, SR_E_INVALID, path, -1, -1, "output is a folder, expected a file path");
    sr_afile *a = calloc(1, sizeof *a);
    if (!a)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    snprintf(a->path, sizeof a->path, "%s", path);
    if (tmp_sibling(a->tmp, sizeof a->tmp, path) != 0) {
        free(a);
        return sr_error_set(err, SR_E_INVALID, path, -1, -1, "path too long");
    }
    a->f = fopen(a->tmp, "wb");
    if (!a->f) {
        sr_status s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create %s: %s", a->tmp, strerror(errno));
        free(a);
        return s;
    }
    *out = a;
    return SR_OK;
}

FILE *sr_afile_stream(sr_afile *f) { return f->f; }
const char *sr_afile_tmp_path(const sr_afile *f) { return f->tmp; }

sr_status sr_afile_commit(sr_afile *a, sr_error *err)
{
    sr_status s = SR_OK;
    if (fflush(a->f) != 0 || ferror(a->f))
        s = sr_error_set(err, SR_E_IO, a->path, -1, -1, "write failed: %s", strerror(errno));
    else if (durable() && fsync(fileno(a->f)) != 0)
        s = sr_error_set(err, SR_E_IO, a->path, -1, -1, "fsync failed: %s", strerror(errno));
    else if (sr_fs_injected_failure())
        s = sr_error_set(err, SR_E_IO, a->path, -1, -1, "injected write failure (test)");
    if (fclose(a->f) != 0 && s == SR_OK)
        s = sr_error_set(err, SR_E_IO, a->path, -1, -1, "close failed: %s", strerror(errno));
    if (s == SR_OK && rename(a->tmp, a->path) != 0)
        s = sr_error_set(err, SR_E_IO, a->path, -1, -1, "cannot rename into place: %s", strerror(errno));
    if (s != SR_OK)
        unlink(a->tmp);
    else
        fsync_parent(a->path);
    free(a);
    return s;
}

void sr_afile_abort(sr_afile *a)
{
    if (!a)
        return;
    fclose(a->f);
    unlink(a->tmp);
    free(a);
}

sr_status sr_write_file_atomic(const char *path, const void *data, size_t size, bool force,
                               sr_error *err)
{
    sr_afile *a;
    sr_status s = sr_afile_open(path, force, &a, err);
    if (s != SR_OK)
        return s;
    if (size && fwrite(data, 1, size, sr_afile_stream(a)) != size) {
        sr_afile_abort(a);
        return sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    }
    return sr_afile_commit(a, err);
}

/* ---- one folder ---- */
struct sr_adir {
    char path[4096];
    char tmp[4200];
};

sr_status sr_adir_begin(const char *path, bool force, sr_adir **out, sr_error *err)
{
    *out = NULL;
    if (sr_path_exists(path)) {
        if (!force)
            return sr_error_set(err, SR_E_EXISTS, path, -1, -1, "output exists");
        if (!sr_path_is_dir(path))
            return sr_error_set(err, SR_E_INVALID, path, -1, -1, "output exists and is not a folder");
    }
    char copy[4096];
    snprintf(copy, sizeof copy, "%s", path);
    sr_status s = sr_mkdirs(dirname(copy), err);
    if (s != SR_OK)
        return s;
    sr_adir *d = calloc(1, sizeof *d);
    if (!d)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    snprintf(d->path, sizeof d->path, "%s", path);
    if (tmp_sibling(d->tmp, sizeof d->tmp, path) != 0 || mkdir(d->tmp, 0777) != 0) {
        s = sr_error_set(err, SR_E_IO, path, -1, -1, "cannot create temporary folder: %s", strerror(errno));
        free(d);
        return s;
    }
    *out = d;
    return SR_OK;
}

const char *sr_adir_path(const sr_adir *d) { return d->tmp; }

static int fsync_tree(const char *path)
{
    DIR *dir = opendir(path);
    if (!dir)
        return -1;
    struct dirent *e;
    int rc = 0;
    while ((e = readdir(dir)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char child[4096];
        if (!sr_path_join(child, sizeof child, path, e->d_name))
            continue;
        if (sr_path_is_dir(child)) {
            rc |= fsync_tree(child);
            continue;
        }
        int fd = open(child, O_RDONLY);
        if (fd < 0 || fsync(fd) != 0)
            rc = -1;
        if (fd >= 0)
            close(fd);
    }
    closedir(dir);
    int fd = open(path, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
    return rc;
}

sr_status sr_adir_commit(sr_adir *d, sr_error *err)
{
    sr_status s = SR_OK;
    char old[4300] = "";
    if (durable() && fsync_tree(d->tmp) != 0)
        s = sr_error_set(err, SR_E_IO, d->path, -1, -1, "fsync of the new files failed");
    else if (sr_fs_injected_failure())
        s = sr_error_set(err, SR_E_IO, d->path, -1, -1, "injected write failure (test)");
    if (s == SR_OK && sr_path_exists(d->path)) {
        /* Move the earlier output aside; removed only once the new one is in place. */
        snprintf(old, sizeof old, "%s.old", d->tmp);
        if (rename(d->path, old) != 0)
            s = sr_error_set(err, SR_E_IO, d->path, -1, -1, "cannot move the earlier output aside: %s",
                             strerror(errno));
    }
    if (s == SR_OK && rename(d->tmp, d->path) != 0) {
        s = sr_error_set(err, SR_E_IO, d->path, -1, -1, "cannot rename into place: %s", strerror(errno));
        if (old[0])
            rename(old, d->path); /* put the earlier output back */
        old[0] = '\0';
    }
    if (s != SR_OK)
        sr_remove_tree(d->tmp);
    else
        fsync_parent(d->path);
    if (old[0])
        sr_remove_tree(old);
    free(d);
    return s;
}

void sr_adir_abort(sr_adir *d)
{
    if (!d)
        return;
    sr_remove_tree(d->tmp);
    free(d);
}
