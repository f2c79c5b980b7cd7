/* units.c — logger units to SI. Factors are exact by definition where a
 * definition exists: inch = 0.0254 m, pound-force = 4.4482216152605 N
 * (avoirdupois pound 0.45359237 kg times g0), g0 = 9.80665 m/s^2, psi =
 * lbf/in^2, knot = 1852 m / 3600 s. Unit "logic" (SoMat digital inputs) is
 * a 0/1 switch: dimensionless, quantity "switch". */
#include "snowride/units.h"

#include <ctype.h>
#include <stdio.h>
#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define INCH 0.0254
#define LBF 4.4482216152605
#define LB 0.45359237

static const sr_unit table[] = {
    /* length */
    {"m", "m", 1.0, 0.0, "length"},
    {"mm", "m", 1e-3, 0.0, "length"},
    {"cm", "m", 1e-2, 0.0, "length"},
    {"km", "m", 1e3, 0.0, "length"},
    {"in", "m", INCH, 0.0, "length"},
    {"ft", "m", 12 * INCH, 0.0, "length"},
    /* time */
    {"s", "s", 1.0, 0.0, "time"},
    {"ms", "s", 1e-3, 0.0, "time"},
    {"min", "s", 60.0, 0.0, "time"},
    {"h", "s", 3600.0, 0.0, "time"},
    /* velocity */
    {"m/s", "m/s", 1.0, 0.0, "velocity"},
    {"km/h", "m/s", 1.0 / 3.6, 0.0, "velocity"},
    {"mph", "m/s", 1609.344 / 3600.0, 0.0, "velocity"},
    {"mm/s", "m/s", 1e-3, 0.0, "velocity"},
    {"in/s", "m/s", INCH, 0.0, "velocity"},
    {"kn", "m/s", 1852.0 / 3600.0, 0.0, "velocity"}, /* knot: 1 nmi/h, nmi = 1852 m */
    /* acceleration */
    {"m/s^2", "m/s^2", 1.0, 0.0, "acceleration"},
    {"g", "m/s^2", SR_G0, 0.0, "acceleration"},
    {"mm/s^2", "m/s^2", 1e-3, 0.0, "acceleration"},
    /* angle, angular velocity */
    {"rad", "rad", 1.0, 0.0, "angle"},
    {"deg", "rad", PI / 180.0, 0.0, "angle"},
    {"rad/s", "rad/s", 1.0, 0.0, "angular_velocity"},
    {"deg/s", "rad/s", PI / 180.0, 0.0, "angular_velocity"},
    {"rpm", "rad/s", 2.0 * PI / 60.0, 0.0, "angular_velocity"},
    {"rad/s^2", "rad/s^2", 1.0, 0.0, "angular_acceleration"},
    /* force, torque */
    {"N", "N", 1.0, 0.0, "force"},
    {"kN", "N", 1e3, 0.0, "force"},
    {"lbf", "N", LBF, 0.0, "force"},
    {"N*m", "N*m", 1.0, 0.0, "torque"},
    {"lbf*ft", "N*m", LBF * 12 * INCH, 0.0, "torque"},
    {"lbf*in", "N*m", LBF * INCH, 0.0, "torque"},
    /* stiffness, damping */
    {"N/m", "N/m", 1.0, 0.0, "stiffness"},
    {"N/mm", "N/m", 1e3, 0.0, "stiffness"},
    {"lbf/in", "N/m", LBF / INCH, 0.0, "stiffness"},
    {"N*s/m", "N*s/m", 1.0, 0.0, "damping"},
    {"lbf*s/in", "N*s/m", LBF / INCH, 0.0, "damping"},
    /* pressure */
    {"Pa", "Pa", 1.0, 0.0, "pressure"},
    {"kPa", "Pa", 1e3, 0.0, "pressure"},
    {"MPa", "Pa", 1e6, 0.0, "pressure"},
    {"bar", "Pa", 1e5, 0.0, "pressure"},
    {"psi", "Pa", LBF / (INCH * INCH), 0.0, "pressure"},
    /* mass */
    {"kg", "kg", 1.0, 0.0, "mass"},
    {"lb", "kg", LB, 0.0, "mass"},
    /* electrical (raw logger units: calibrated by the manifest) */
    {"V", "V", 1.0, 0.0, "voltage"},
    {"mV", "V", 1e-3, 0.0, "voltage"},
    {"uV", "V", 1e-6, 0.0, "voltage"},
    /* strain */
    {"ue", "", 1e-6, 0.0, "strain"},
    /* temperature */
    {"K", "K", 1.0, 0.0, "temperature"},
    {"degC", "K", 1.0, 273.15, "temperature"},
    {"degF", "K", 5.0 / 9.0, 459.67 * 5.0 / 9.0, "temperature"},
    /* frequency */
    {"Hz", "Hz", 1.0, 0.0, "frequency"},
    /* dimensionless */
    {"", "", 1.0, 0.0, "dimensionless"},
    {"1", "", 1.0, 0.0, "dimensionless"},
    {"%", "", 1e-2, 0.0, "dimensionless"},
    /* a digital input as SoMat writes it (0/1): a switch, thresholded */
    {"logic", "", 1.0, 0.0, "switch"},
};

static const struct {
    const char *alias, *name;
} aliases[] = {
    {"\xc2\xb0/s", "deg/s"}, {"deg/sec", "deg/s"}, {"dps", "deg/s"}, {"\xc2\xb0", "deg"},
    {"kph", "km/h"},          {"m/s2", "m/s^2"},    {"m/s/s", "m/s^2"}, {"G", "g"},
    {"Nm", "N*m"},            {"N.m", "N*m"},       {"ft-lbf", "lbf*ft"}, {"lb/in", "lbf/in"},
    {"sec", "s"},             {"volts", "V"},       {"Volts", "V"},     {"\xc2\xb0" "C", "degC"},
    {"RPM", "rpm"},           {"mu_e", "ue"},       {"microstrain", "ue"},
    /* spellings seen in real SoMat files (../shared/realdata) */
    {"millivolts", "mV"},     {"Degrees C", "degC"}, {"deg C", "degC"}, {"Seconds", "s"},
    {"seconds", "s"},         {"deg F", "degF"},     {"Degrees F", "degF"},
    /* SoMat/eDAQ spellings of other example files (issue 18): one run store
     * had speed_mph in m/s beside speed_kn still in knots */
    {"Second", "s"},          {"second", "s"},       {"Meters", "m"},    {"meters", "m"},
    {"Meter", "m"},           {"metres", "m"},       {"Feet", "ft"},     {"feet", "ft"},
    {"Inches", "in"},         {"inches", "in"},      {"Millimeters", "mm"},
    {"millimeters", "mm"},    {"Kilometers", "km"},  {"Degrees", "deg"}, {"degrees", "deg"},
    {"Degree", "deg"},        {"Radians", "rad"},    {"radians", "rad"}, {"knots", "kn"},
    {"Knots", "kn"},          {"knot", "kn"},        {"kt", "kn"},       {"kts", "kn"},
    {"MPH", "mph"},           {"km/hr", "km/h"},     {"m/sec", "m/s"},   {"Deg/Sec", "deg/s"},
    {"Degrees/Second", "deg/s"}, {"Hertz", "Hz"},    {"Percent", "%"},   {"percent", "%"},
    {"Volt", "V"},            {"Logic", "logic"},    {"LOGIC", "logic"}, {"g's", "g"},
    {"G's", "g"},
};

sr_status sr_unit_lookup(const char *name, const sr_unit **out)
{
    char buf[64];
    while (*name && isspace((unsigned char)*name))
        name++;
    size_t len = strlen(name);
    while (len && isspace((unsigned char)name[len - 1]))
        len--;
    if (len >= sizeof buf)
        return SR_E_NOTFOUND;
    memcpy(buf, name, len);
    buf[len] = '\0';
    for (size_t i = 0; i < sizeof aliases / sizeof aliases[0]; i++)
        if (!strcmp(buf, aliases[i].alias)) {
            snprintf(buf, sizeof buf, "%s", aliases[i].name);
            break;
        }
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (!strcmp(buf, table[i].name)) {
            *out = &table[i];
            return SR_OK;
        }
    return SR_E_NOTFOUND;
}

size_t sr_unit_count(void) { return sizeof table / sizeof table[0]; }
const sr_unit *sr_unit_at(size_t i) { return i < sr_unit_count() ? &table[i] : NULL; }
