/* libFuzzer harness: the measured-data reader (rw_csv_read_string).
 *
 * The first byte picks min_cols (0..3, bits 0-1) and the flags (RW_CSV_EMPTY_NAN,
 * RW_CSV_INF, RW_CSV_TEXT: bits 2-4); the rest is the CSV text.  On success every
 * cell is checked against the table's shape (ncols, nrows, line numbers increasing),
 * every text field is a string whose value is NaN, and the named-column lookup is
 * exercised. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/csv.h"
#include "railwear/error.h"
#include "railwear/log.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int quiet;
    if (!quiet) {
        rw_log_set_level(RW_LOG_QUIET);
        rw_error_init_gsl(); /* as main() does: GSL errors are return codes */
        quiet = 1;
    }
    if (size == 0)
        return 0;
    size_t min_cols = data[0] % 4;
    unsigned flags = (unsigned)(data[0] >> 2) & (RW_CSV_EMPTY_NAN | RW_CSV_INF | RW_CSV_TEXT);
    char *text = malloc(size);
    if (!text)
        return 0;
    memcpy(text, data + 1, size - 1);
    text[size - 1] = '\0';

    rw_csv_table t;
    memset(&t, 0xA5, sizeof t);
    rw_error_clear();
    int rc = rw_csv_read_string_flags(text, "fuzz.csv", min_cols, flags, &t);
    if (rc != 0) {
        if (rc > 0 || rc < RW_EINTERNAL || rw_error_message()[0] == '\0')
            abort();
    } else {
        if (t.nrows > 0 && (t.ncols == 0 || t.ncols < min_cols || !t.data || !t.line))
            abort();
        volatile double sum = 0;
        for (size_t r = 0; r < t.nrows; r++) {
            if (r > 0 && t.line[r] <= t.line[r - 1])
                abort();
            for (size_t c = 0; c < t.ncols; c++) {
                const char *tx = rw_csv_text(&t, r, c);
                if (tx && (strlen(tx) > size || rw_csv_at(&t, r, c) == rw_csv_at(&t, r, c)))
                    abort(); /* a text field reads as NaN */
                sum += rw_csv_at(&t, r, c);
            }
        }
        (void)sum;
        if (t.text && !(flags & RW_CSV_TEXT))
            abort();
        if (t.names) {
            for (size_t c = 0; c < t.ncols; c++)
                if (!t.names[c] || rw_csv_column(&t, t.names[c]) < 0)
                    abort();
        }
        (void)rw_csv_column(&t, "s_mm");
    }
    rw_csv_free(&t);
    free(text);
    return 0;
}
