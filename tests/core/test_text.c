/* sr_trim (core/text.h): checked against its contract written in text.h —
 * every character isspace() accepts is cut from both ends (space, tab,
 * newline, carriage return, vertical tab, form feed), inner blanks stay, the
 * result points into the caller's buffer, an all-blank field becomes "". */
#include <string.h>
#include "snowride/text.h"
#include "testlib.h"

int main(void)
{
    char a[] = " \t\r\n\v\f 12.5 m \t\r\n";
    char *t = sr_trim(a);
    SR_CHECK(!strcmp(t, "12.5 m"), "every blank cut from both ends: '%s'", t);
    SR_CHECK(t >= a && t < a + sizeof a, "the result points into the buffer");
    char b[] = "Vxl";
    SR_CHECK(sr_trim(b) == b && !strcmp(b, "Vxl"), "a field without blanks is itself");
    char c[] = " \t \n";
    SR_CHECK(!strcmp(sr_trim(c), ""), "an all-blank field becomes empty");
    char d[] = "";
    SR_CHECK(!strcmp(sr_trim(d), ""), "an empty field stays empty");
    char e[] = "a  b\tc";
    SR_CHECK(!strcmp(sr_trim(e), "a  b\tc"), "inner blanks are kept");
    return sr_test_end();
}
