/* Units: every entry of the conversion table is checked against a value
 * written here independently from its definition (NIST SP 811 factors); an
 * entry of the table without a check here fails the test. */
#include <math.h>
#include <string.h>

#include "snowride/units.h"
#include "testlib.h"

static const struct {
    const char *name, *si;
    double one_in_si; /* value of 1 <name> in SI */
    double offset;
} expected[] = {
    {"m", "m", 1, 0}, {"mm", "m", 0.001, 0}, {"cm", "m", 0.01, 0}, {"km", "m", 1000, 0},
    {"in", "m", 0.0254, 0}, {"ft", "m", 0.3048, 0}, {"s", "s", 1, 0}, {"ms", "s", 0.001, 0},
    {"min", "s", 60, 0}, {"h", "s", 3600, 0}, {"m/s", "m/s", 1, 0}, {"km/h", "m/s", 0.27777777777777778, 0},
    {"mph", "m/s", 0.44704, 0}, {"mm/s", "m/s", 0.001, 0}, {"in/s", "m/s", 0.0254, 0},
    {"m/s^2", "m/s^2", 1, 0}, {"g", "m/s^2", 9.80665, 0}, {"mm/s^2", "m/s^2", 0.001, 0},
    {"rad", "rad", 1, 0}, {"deg", "rad", 0.017453292519943295, 0}, {"rad/s", "rad/s", 1, 0},
    {"deg/s", "rad/s", 0.017453292519943295, 0}, {"rpm", "rad/s", 0.10471975511965977, 0},
    {"rad/s^2", "rad/s^2", 1, 0}, {"N", "N", 1, 0}, {"kN", "N", 1000, 0}, {"lbf", "N", 4.4482216152605, 0},
    {"N*m", "N*m", 1, 0}, {"lbf*ft", "N*m", 1.3558179483314004, 0}, {"lbf*in", "N*m", 0.1129848290276167, 0},
    {"N/m", "N/m", 1, 0}, {"N/mm", "N/m", 1000, 0}, {"lbf/in", "N/m", 175.12683524647639, 0},
    {"N*s/m", "N*s/m", 1, 0}, {"lbf*s/in", "N*s/m", 175.12683524647639, 0}, {"Pa", "Pa", 1, 0},
    {"kPa", "Pa", 1000, 0}, {"MPa", "Pa", 1e6, 0}, {"bar", "Pa", 1e5, 0}, {"psi", "Pa", 6894.7572931683608, 0},
    {"kg", "kg", 1, 0}, {"lb", "kg", 0.45359237, 0}, {"V", "V", 1, 0}, {"mV", "V", 0.001, 0},
    {"uV", "V", 1e-6, 0}, {"ue", "", 1e-6, 0}, {"K", "K", 1, 0}, {"degC", "K", 1, 273.15},
    {"degF", "K", 5.0 / 9.0, 459.67 * 5.0 / 9.0},
    {"Hz", "Hz", 1, 0}, {"", "", 1, 0}, {"1", "", 1, 0}, {"%", "", 0.01, 0},
    {"kn", "m/s", 0.51444444444444444, 0}, /* 1852 m / 3600 s (NIST SP 811 B.8) */
    {"logic", "", 1, 0},
};
#define NEXP (sizeof expected / sizeof expected[0])
#define REL 1e-14 /* definitions are exact; allow rounding of the factor products */

int main(void)
{
    sr_test_begin("core_units");
    for (size_t i = 0; i < sr_unit_count(); i++) {
        const sr_unit *u = sr_unit_at(i);
        size_t k = 0;
        while (k < NEXP && strcmp(expected[k].name, u->name) != 0)
            k++;
        if (!SR_CHECK(k < NEXP, "table entry '%s' has an independent check", u->name))
            continue;
        double si = 1.0 * u->scale + u->offset;
        SR_CHECK(!strcmp(u->si, expected[k].si) &&
                     fabs(si - (expected[k].one_in_si + expected[k].offset)) <=
                         REL * fabs(expected[k].one_in_si + expected[k].offset),
                 "1 %s = %.17g %s", u->name, si, u->si);
    }
    SR_CHECK(sr_unit_count() == NEXP, "every expected unit is in the table (%zu of %zu)", sr_unit_count(), NEXP);
    /* Examples from the seed: 81 lbf/in front coils = 14185 N/m (§4.2, Table 4.1 text);
     * 200 psi gas = 1.379 MPa; 300 psi = 2.068 MPa. */
    const sr_unit *u;
    sr_unit_lookup("lbf/in", &u);
    sr_check_rel("81 lbf/in in N/m", 81 * u->scale, 14185, 5e-4, "seed §4.2 quotes 14185 N/m (81 lbf/in)");
    sr_unit_lookup("psi", &u);
    sr_check_rel("200 psi in MPa", 200 * u->scale / 1e6, 1.379, 5e-4, "seed §4.2: 1.379 MPa (200 psi)");
    /* Aliases and blanks. */
    SR_CHECK(sr_unit_lookup("  deg/sec ", &u) == SR_OK && !strcmp(u->name, "deg/s"), "alias 'deg/sec' with blanks");
    SR_CHECK(sr_unit_lookup("\xc2\xb0/s", &u) == SR_OK && !strcmp(u->si, "rad/s"), "alias degree sign per second");
    SR_CHECK(sr_unit_lookup("furlong", &u) == SR_E_NOTFOUND, "unknown unit is SR_E_NOTFOUND");
    sr_unit_lookup("degC", &u);
    SR_CHECK(fabs(-40 * u->scale + u->offset - 233.15) < 1e-12, "-40 degC = 233.15 K (offset)");
    SR_CHECK(sr_unit_lookup("deg F", &u) == SR_OK && fabs(-40 * u->scale + u->offset - 233.15) < 1e-12 &&
                 fabs(212 * u->scale + u->offset - 373.15) < 1e-12,
             "-40 degF = 233.15 K and 212 degF = 373.15 K");
    SR_CHECK(sr_unit_lookup("millivolts", &u) == SR_OK && u->scale == 1e-3, "'millivolts' as in real SoMat files");
    SR_CHECK(sr_unit_lookup("Seconds", &u) == SR_OK && u->scale == 1, "'Seconds' as in real SoMat files");
    /* SoMat spellings of issue 18, each against the unit it means */
    static const struct { const char *spelled, *means; } somat[] = {
        {"Meters", "m"}, {"Degrees", "deg"}, {"knots", "kn"}, {"Second", "s"}, {"logic", "logic"},
        {"MPH", "mph"}, {"Feet", "ft"}, {"Knots", "kn"}, {"Percent", "%"},
    };
    for (size_t i = 0; i < sizeof somat / sizeof *somat; i++) {
        const sr_unit *a = NULL;
        SR_CHECK(sr_unit_lookup(somat[i].spelled, &a) == SR_OK && !strcmp(a->name, somat[i].means),
                 "SoMat '%s' is %s", somat[i].spelled, somat[i].means);
    }
    sr_unit_lookup("knots", &u);
    sr_check_rel("10 knots in m/s", 10 * u->scale, 5.1444444444444, 1e-12, "1 kn = 1852/3600 m/s");
    SR_CHECK(sr_unit_lookup("logic", &u) == SR_OK && !strcmp(u->what, "switch"),
             "'logic' is a switch (quantity)");
    return sr_test_end();
}
