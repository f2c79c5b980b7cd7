/* ingest_convert.c — `snowride-ingest convert` against the decode alone and
 * the I/O bound, with the convert's peak memory (issue 18 item 1).
 *
 * For each file (written here with snowride's SIE writer into a fresh
 * folder under /tmp, int16 time histories, 32768-sample blocks, indexed):
 *   A: >= 200 MB, 4 channels at 2 kHz (the file of ingest_throughput.c);
 *   B: a test day, 2 h x 32 channels x 2.5 kHz = 576 M samples (1.15 GB),
 *      skipped with --no-day;
 * it times, page cache warm (the file read once; nothing dropped), five
 * rounds of, in this order,
 *   convert : the program, `snowride-ingest convert FILE -o RUNDIR -q`, as
 *             a child; peak memory = the child's getrusage ru_maxrss, CPU time
 *             its ru_utime + ru_stime; the store removed after;
 *   I/O     : `cat FILE > /dev/null` plus `dd if=/dev/zero bs=1M` writing
 *             as many bytes as the run store holds into the same folder
 *             (removed after); CPU time of cat and dd (RUSAGE_CHILDREN);
 * with the share of the file in the page cache (mincore) before each, then
 *   decode  : sr_sie_open + sr_sie_decode_values_all in this process.
 * Neither convert nor dd fsyncs (convert does with SNOWRIDE_FSYNC=1 only):
 * both leave their writes to the page cache. The bound moves with the
 * cache's state (0.27-1.16 s on the reference VM for the 208 MB file), so
 * each round is printed with its own ratio, then the ratio of the medians
 * (convert's median against the bound's median), beside the ratio of the
 * CPU times, and how many rounds met 4x on their own and against the
 * median bound. Prints the peak memory against the target 64 MiB +
 * 1 MiB per channel and the load average. Everything it wrote is deleted.
 * Usage: bench_ingest_convert [MB] [--no-day]
 * [--day-s SECONDS] (the day's length, default 7200 s). */
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "snowride/fsutil.h"
#include "snowride/proc.h"
#include "snowride/sie.h"
#include "snowride/sie_write.h"

#define RUNS 5 /* rounds of convert + I/O bound: medians printed */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int write_file(const char *path, int nch, double rate, long long per_ch)
{
    sr_sie_writer_options wo = sr_sie_writer_options_default();
    wo.block_samples = 32768;
    wo.index = true;
    sr_sie_writer *w;
    sr_error err;
    if (sr_sie_writer_open(path, true, &wo, &w, &err) != SR_OK) {
        fprintf(stderr, "%s\n", err.what);
        return 3;
    }
    sr_sie_writer_begin_test(w, "2026-12-14T00:00:00Z", NULL, &err);
    int ch[64];
    for (int c = 0; c < nch; c++) {
        sr_sie_channel_spec s = sr_sie_channel_spec_default();
        char name[16];
        snprintf(name, sizeof name, "acc%d", c);
        s.name = name;
        s.units = "g";
        s.rate = rate;
        s.type = SR_SIE_INT16;
        s.scale = 16.0 / 32767;
        s.range_min = -16;
        s.range_max = 16;
        sr_sie_writer_add_channel(w, &s, &ch[c], &err);
    }
    int16_t buf[4096];
    unsigned long long rng = 1234567;
    for (long long i = 0; i < per_ch; i += 4096) {
        size_t n = per_ch - i < 4096 ? (size_t)(per_ch - i) : 4096;
        for (int c = 0; c < nch; c++) {
            /* a vibration-like signal: two tones plus noise of a few LSB */
            for (size_t k = 0; k < n; k++) {
                rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                double t = (double)(i + (long long)k) / rate;
                buf[k] = (int16_t)(6000.0 * sin(2 * M_PI * (3.0 + c) * t) +
                                   2000.0 * sin(2 * M_PI * 41.0 * t) +
                                   (double)((rng >> 33) % 9) - 4.0);
            }
            if (sr_sie_writer_append_raw(w, ch[c], buf, n, &err) != SR_OK) {
                fprintf(stderr, "%s\n", err.what);
                return 3;
            }
        }
    }
    if (sr_sie_writer_close(w, &err) != SR_OK) {
        fprintf(stderr, "%s\n", err.what);
        return 3;
    }
    return 0;
}

typedef struct sink { double sum; long long n; } sink;

static sr_status consume(void *user, size_t i, const sr_sie_values *c, sr_error *err)
{
    (void)i;
    (void)err;
    sink *k = user;
    for (size_t j = 0; j < c->n; j++)
        k->sum += c->v[j];
    k->n += (long long)c->n;
    return SR_OK;
}

static double decode(const char *path, long long *samples)
{
    sr_sie_read_options o = sr_sie_read_options_default();
    double t0 = now();
    sr_sie_file *f;
    sr_error err;
    sink k = {0, 0};
    if (sr_sie_open(path, &o, &f, &err) != SR_OK) {
        fprintf(stderr, "open: %s\n", err.what);
        exit(3);
    }
    for (size_t t = 0; t < sr_sie_test_count(f); t++)
        if (sr_sie_decode_values_all(f, sr_sie_test_at(f, t)->id, consume, &k, &err) != SR_OK) {
            fprintf(stderr, "decode: %s\n", err.what);
            exit(3);
        }
    sr_sie_close(f);
    *samples = k.n;
    return now() - t0;
}

/* run argv as a child; its wall time, exit code, peak RSS (KiB) and CPU
 * time (user + system, s: what a loaded machine does not inflate) */
static double run_child(char *const argv[], int *rc, long *maxrss_kib, double *cpu)
{
    double t0 = now();
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv);
        _exit(127);
    }
    int st = 0;
    struct rusage ru;
    wait4(pid, &st, 0, &ru);
    *rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    *maxrss_kib = ru.ru_maxrss;
    *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    return now() - t0;
}

/* CPU seconds of the waited-for children so far (cat and dd under sh). */
static double children_cpu(void)
{
    struct rusage ru;
    getrusage(RUSAGE_CHILDREN, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

static long long dir_bytes(const char *dir)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "du -sb '%s'", dir);
    FILE *p = popen(cmd, "r");
    long long b = 0;
    if (p) {
        if (fscanf(p, "%lld", &b) != 1)
            b = 0;
        pclose(p);
    }
    return b;
}

/* Share of the file's pages in the page cache (mincore), in %. */
static double cached_pct(const char *path)
{
    int fd = open(path, O_RDONLY);
    struct stat sb;
    if (fd < 0 || fstat(fd, &sb) != 0 || sb.st_size == 0) {
        if (fd >= 0)
            close(fd);
        return NAN;
    }
    void *m = mmap(NULL, (size_t)sb.st_size, PROT_READ, MAP_SHARED, fd, 0);
    close(fd);
    if (m == MAP_FAILED)
        return NAN;
    long pg = sysconf(_SC_PAGESIZE);
    size_t np = ((size_t)sb.st_size + (size_t)pg - 1) / (size_t)pg, in = 0;
    unsigned char *vec = malloc(np);
    if (vec && mincore(m, (size_t)sb.st_size, vec) == 0)
        for (size_t i = 0; i < np; i++)
            in += vec[i] & 1;
    free(vec);
    munmap(m, (size_t)sb.st_size);
    return 100.0 * (double)in / (double)np;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *x, int n)
{
    double s[RUNS];
    memcpy(s, x, (size_t)n * sizeof *s);
    qsort(s, (size_t)n, sizeof *s, cmp_d);
    return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

typedef struct timing {
    double conv[RUNS], conv_cpu[RUNS], io[RUNS], io_cpu[RUNS], cached[RUNS];
    long rss;
    long long store;
} timing;

/* RUNS rounds, each the convert then the I/O bound, in the same cache
 * state (the file read once before; nothing dropped): the convert as a
 * child (`convert FILE -o RUNDIR -q --force`, its store removed after), the
 * bound as `cat FILE > /dev/null` + `dd if=/dev/zero bs=1M` of the store's
 * bytes into the same folder (removed after). Neither fsyncs (convert
 * does only with SNOWRIDE_FSYNC=1), so both leave their writes to the page
 * cache alike. */
static int rounds(const char *path, const char *out, const char *tmp, const char *prog, timing *tm)
{
    char cmd[2400];
    char *argv[] = {(char *)prog, "convert", (char *)path, "-o", (char *)out, "-q", "--force", NULL};
    for (int r = 0; r < RUNS; r++) {
        int rc;
        long rss;
        tm->cached[r] = cached_pct(path);
        tm->conv[r] = run_child(argv, &rc, &rss, &tm->conv_cpu[r]);
        if (rc != 0) {
            fprintf(stderr, "convert exited %d\n", rc);
            return 3;
        }
        tm->rss = rss > tm->rss ? rss : tm->rss;
        tm->store = dir_bytes(out);
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
        if (system(cmd) != 0)
            return 3;
        double c0 = children_cpu(), t0 = now();
        snprintf(cmd, sizeof cmd,
                 "cat '%s' >/dev/null && dd if=/dev/zero of='%s/io_bound.bin' bs=1M count=%lld "
                 "status=none",
                 path, tmp, (tm->store + (1 << 20) - 1) >> 20);
        if (system(cmd) != 0)
            return 3;
        tm->io[r] = now() - t0;
        tm->io_cpu[r] = children_cpu() - c0;
        snprintf(cmd, sizeof cmd, "rm -f '%s/io_bound.bin'", tmp);
        if (system(cmd) != 0)
            return 3;
    }
    return 0;
}

static void report(const timing *tm, int nch, long long ns, double tdec)
{
    double target_mib = 64.0 + nch;
    printf("  run store          : %.1f MB (%lld samples)\n", (double)tm->store / 1e6, ns);
    double mio = median(tm->io, RUNS);
    int met_own = 0, met_med = 0;
    for (int r = 0; r < RUNS; r++) {
        double own = tm->conv[r] / tm->io[r];
        met_own += own <= 4;
        met_med += tm->conv[r] / mio <= 4;
        printf("  round %d            : convert %6.2f s (CPU %5.2f s), I/O bound %5.2f s (CPU %4.2f "
               "s), %5.2f x, file %3.0f %% cached\n",
               r + 1, tm->conv[r], tm->conv_cpu[r], tm->io[r], tm->io_cpu[r], own, tm->cached[r]);
    }
    double mc = median(tm->conv, RUNS);
    double mcc = median(tm->conv_cpu, RUNS), mioc = median(tm->io_cpu, RUNS);
    printf("  convert (program)  : %8.2f s   median of %d; peak memory %.1f MiB (target <= %.0f MiB: "
           "%s)\n",
           mc, RUNS, (double)tm->rss / 1024.0, target_mib,
           tm->rss / 1024.0 <= target_mib ? "met" : "NOT met");
    printf("  convert CPU time   : %8.2f s   median (user + system, both threads)\n", mcc);
    printf("  decode alone       : %8.2f s\n", tdec);
    printf("  I/O bound          : %8.2f s   median (cat FILE + dd of the run store's bytes; CPU "
           "%.2f s)\n", mio, mioc);
    printf("  convert / I/O bound: %8.2f x   (target <= 4: %s); CPU %.2f x; convert / decode %.1f x\n",
           mc / mio, mc / mio <= 4 ? "met" : "NOT met", mcc / mioc, mc / tdec);
    printf("  rounds within 4x   : %d of %d against their own bound, %d of %d against the median "
           "bound\n", met_own, RUNS, met_med, RUNS);
}

static int one(const char *what, const char *tmp, const char *prog, int nch, double rate,
               long long per_ch)
{
    char path[800], out[800], cmd[2400];
    snprintf(path, sizeof path, "%s/%s.sie", tmp, what);
    snprintf(out, sizeof out, "%s/%s_run", tmp, what);
    double tw = now();
    if (write_file(path, nch, rate, per_ch))
        return 3;
    tw = now() - tw;
    struct stat sb;
    stat(path, &sb);
    printf("\n[%s] %d int16 channels x %lld samples at %g Hz (%.0f s): %.1f MB, written in "
           "%.1f s; load average %.2f\n", what, nch, per_ch, rate, (double)per_ch / rate,
           (double)sb.st_size / 1e6, tw, sr_load_average());
    snprintf(cmd, sizeof cmd, "cat '%s' >/dev/null", path);
    if (system(cmd) != 0) /* page cache warm for everyone */
        return 3;
    timing tm = {.rss = 0};
    if (rounds(path, out, tmp, prog, &tm))
        return 3;
    long long ns;
    double tdec = decode(path, &ns);
    report(&tm, nch, ns, tdec);
    printf("  load average after : %.2f\n", sr_load_average());
    unlink(path);
    return 0;
}

int main(int argc, char **argv)
{
    double mb = 208.0;
    int day = 1;
    double day_s = 7200;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--no-day"))
            day = 0;
        else if (!strcmp(argv[i], "--day-s") && i + 1 < argc)
            day_s = atof(argv[++i]);
        else
            mb = atof(argv[i]);
    }
    char exe[1024], prog[1200];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return 3;
    exe[n] = 0;
    *strrchr(exe, '/') = 0;
    snprintf(prog, sizeof prog, "%s/../bin/snowride-ingest", exe);
    char tmp[] = "/tmp/snowride-bench-convert-XXXXXX";
    if (!mkdtemp(tmp)) {
        perror("mkdtemp");
        return 3;
    }
    printf("bench_ingest_convert: program %s; wall times, %d rounds each, medians\n", prog, RUNS);
    int rc = one("A", tmp, prog, 4, 2000.0, (long long)(mb * 1e6 / 2 / 4));
    if (rc == 0 && day)
        rc = one("day", tmp, prog, 32, 2500.0, (long long)(day_s * 2500));
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd) != 0)
        rc = 3;
    return rc;
}
