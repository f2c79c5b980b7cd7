/* text.h — the whitespace trim every line-oriented reader of the project
 * (profiles, survey files, spectra, validation tables) applies to its
 * fields, written once. */
#ifndef SNOWRIDE_TEXT_H
#define SNOWRIDE_TEXT_H

/* Cut leading and trailing white space (isspace) from s in place: returns a
 * pointer into s past the leading blanks, with the trailing ones replaced by
 * '\0'. s must be writable and NUL-terminated. */
char *sr_trim(char *s);

#endif
