/* Splitting a CSV line (csv.h). */
#include "csv.h"

#include <string.h>

int bench_csv_split(char *line, char **fields, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        if (*p == '"') {
            fields[n++] = ++p;
            char *w = p;
            while (*p && !(*p == '"' && p[1] != '"')) {
                if (*p == '"') ++p;
                *w++ = *p++;
            }
            if (*p) ++p;
            *w = '\0';
        } else {
            fields[n++] = p;
            p += strcspn(p, ",\n");
        }
        if (*p != ',') {
            *p = '\0';
            break;
        }
        *p++ = '\0';
    }
    return n;
}
