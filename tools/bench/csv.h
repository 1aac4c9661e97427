/* The CSV field splitter bench.csv and peak.csv are read back with (nacre bench --from), on its
 * own so tests/test_bench_csv.c checks the bench's output with the same code. */
#ifndef NACRE_BENCH_CSV_H
#define NACRE_BENCH_CSV_H

/* Splits one CSV line in place (quoted fields with doubled quotes; a trailing newline ends the
 * last field); fields[] point into line. Returns the field count, at most max. */
int bench_csv_split(char *line, char **fields, int max);

#endif
