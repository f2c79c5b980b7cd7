/* test_textlog.c — delimited-text logs: the layouts textlog.h accepts
 * (comma/semicolon/tab, decimal point/comma, unit rows and "name [unit]",
 * time column in s or ms, declared rate), values read back exactly, and the
 * errors (irregular time, no rate, empty) with their line and byte. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/runstore.h"
#include "snowride/textlog.h"
#include "testlib.h"

static sr_run *read_text(const char *text, double rate, sr_error *err)
{
    sr_textlog_options o = sr_textlog_options_default();
    o.sample_rate = rate;
    sr_run *run = NULL;
    sr_textlog_read_memory(text, strlen(text), "mem.csv", &o, &run, err);
    return run;
}

int main(void)
{
    sr_test_begin("ingest_textlog");
    sr_error err;
    sr_run *r = read_text("# logger export\n# second comment\ntime,Azl,speed\ns,g,km/h\n"
                          "0.00,0.5,10\n0.01,-0.25,10.5\n0.02,1e-3,11\n",
                          0, &err);
    if (SR_CHECK(r != NULL, "CSV with a units row")) {
        sr_channel *a = sr_run_find(r, "Azl"), *v = sr_run_find(r, "speed");
        SR_CHECK(r->nchannels == 2 && a && v, "two channels besides time");
        SR_CHECK(a && a->rate == 100 && a->t0 == 0 && a->n == 3, "rate 100 Hz from the time column");
        SR_CHECK(a && !strcmp(a->unit, "g") && v && !strcmp(v->unit, "km/h"), "units from row 2");
        SR_CHECK(a && a->data[0] == 0.5 && a->data[1] == -0.25 && a->data[2] == 1e-3, "values exact");
        sr_run_free(r);
    }
    r = read_text("Zeit [ms];Azl [m/s^2];Dp (mm)\n100;1,5;2\n102;-0,25;3\n104;3;4,75\n", 0, &err);
    if (SR_CHECK(r != NULL, "semicolon, decimal comma, units in names: %s", err.what)) {
        sr_channel *a = sr_run_find(r, "Azl"), *d = sr_run_find(r, "Dp");
        SR_CHECK(a && a->rate == 500 && fabs(a->t0 - 0.1) < 1e-15, "ms time column: 500 Hz, t0 0.1 s");
        SR_CHECK(a && a->data[0] == 1.5 && a->data[1] == -0.25 && d && d->data[2] == 4.75,
                 "decimal comma values");
        SR_CHECK(d && !strcmp(d->unit, "mm") && !strcmp(a->unit, "m/s^2"), "units from names");
        sr_run_free(r);
    }
    r = read_text("a\tb\n1\t2\n3\t4\n\"5\"\t6\n", 50, &err);
    if (SR_CHECK(r != NULL, "TSV with a declared rate")) {
        sr_channel *b = sr_run_find(r, "b");
        SR_CHECK(b && b->rate == 50 && b->n == 3 && b->data[2] == 6 && r->channels[0].data[2] == 5,
                 "declared 50 Hz, quoted field");
        sr_run_free(r);
    }
    r = read_text("\xEF\xBB\xBFtime,x\r\n0,1\r\n0.5,2\r\n", 0, &err);
    SR_CHECK(r && sr_run_find(r, "x") && sr_run_find(r, "x")->rate == 2,
             "UTF-8 byte-order mark and CRLF line ends");
    sr_run_free(r);
    r = read_text("a,b\n1,2\n3,NaN\n", 10, &err);
    SR_CHECK(r && isnan(sr_run_find(r, "b")->data[1]), "NaN accepted");
    sr_run_free(r);

    r = read_text("a,b\n1,2\n", 0, &err);
    SR_CHECK(!r && strstr(err.what, "sample rate"), "no time column and no rate: %s", err.what);
    r = read_text("t,a\n0,1\n0.1,2\n0.25,3\n", 0, &err);
    SR_CHECK(!r && strstr(err.what, "irregular") && strstr(err.what, "line 4") && err.offset == 14,
             "irregular time step at line 4, byte 14: %s (%lld)", err.what, (long long)err.offset);
    r = read_text("", 0, &err);
    SR_CHECK(!r && err.status == SR_E_FORMAT, "empty text");
    r = read_text("t,a\n", 0, &err);
    SR_CHECK(!r && strstr(err.what, "no data rows"), "header only: %s", err.what);
    r = read_text("1,2\n3,4\n", 10, &err);
    SR_CHECK(!r && strstr(err.what, "expected a channel name"), "numeric header rejected");
    r = read_text("t [h],a\n0,1\n1,2\n", 0, &err);
    SR_CHECK(!r && strstr(err.what, "expected s or ms"), "time unit checked");

    /* issue 18: what real exports write. Values checked against the text. */
    r = read_text("time,a,b,\n0,1,2,\n0.1,3,4,\n", 0, &err);
    SR_CHECK(r && r->nchannels == 2 && sr_run_find(r, "b") && sr_run_find(r, "b")->data[1] == 4 &&
                 sr_run_find(r, "a")->rate == 10,
             "a trailing delimiter on every line: two channels, 10 Hz (%s)", r ? "" : err.what);
    sr_run_free(r);
    r = read_text("a,b\n1,inf\n-inf,2\n+Infinity,3\n", 10, &err);
    SR_CHECK(r && isinf(sr_run_find(r, "b")->data[0]) && sr_run_find(r, "b")->data[0] > 0 &&
                 isinf(sr_run_find(r, "a")->data[1]) && sr_run_find(r, "a")->data[1] < 0 &&
                 isinf(sr_run_find(r, "a")->data[2]),
             "inf, -inf, +Infinity read as infinities (%s)", r ? "" : err.what);
    sr_run_free(r);
    r = read_text("time,\"speed, km/h\",\"note \"\"x\"\"\"\n0,\"1.5\",2\n0.5,\"2\",3\n", 0, &err);
    SR_CHECK(r && r->nchannels == 2 && r->channels[0].data[1] == 2 &&
                 !strcmp(r->channels[1].name, "note \"x\"") && r->channels[1].data[0] == 2,
             "quoted fields hold the delimiter (header \"speed, km/h\") and doubled quotes "
             "(%s)", r ? r->channels[0].name : err.what);
    sr_run_free(r);
    r = read_text("a,b\n\"1\"x,2\n", 10, &err);
    SR_CHECK(!r && strstr(err.what, "after a closing quote"), "text after a quote refused: %s",
             err.what);
    r = read_text("a,b\n\"1,2\n", 10, &err);
    SR_CHECK(!r && strstr(err.what, "unclosed quote") && err.offset == 4,
             "unclosed quote at byte 4: %s", err.what);
    r = read_text("a,b\n1,1e999\n", 10, &err);
    SR_CHECK(!r, "an overflowing number (1e999) is still refused");
    return sr_test_end();
}
