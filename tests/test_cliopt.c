/* Tests for the command-line parser (cliopt.h).  The reference is the getopt_long
 * convention (POSIX getopt, GNU long options): --name=value and --name value,
 * -x value and -xvalue, "--" ends the options, a unique prefix names a long option. */
#include "rw_test_support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railwear/cliopt.h"
#include "railwear/error.h"

enum { O_OUT = 1, O_SET, O_SWEEP, O_QUIET, O_GEN };

static const rw_cli_option table[] = {
    {"out", 'o', 1, O_OUT, "DIR", "output directory"},
    {"set", 0, 1, O_SET, "KEY=VALUE", "an override\n(repeatable)"},
    {"sweep", 0, 1, O_SWEEP, "FILE", "a sweep"},
    {"quiet", 'q', 0, O_QUIET, NULL, "no messages"},
    {NULL, 0, 0, 0, NULL, "Tools:"},
    {"generate", 0, 1, O_GEN, "NAME OUT_FILE", "write one"},
};

static const rw_cli_help help = RW_CLI_HELP_OF(NULL, table, NULL);

/* Parse the words after "cmd" and write what came back, one "id:value" or
 * "?text" / "missing:text" / "arg:value" a word, into out. */
static void parse(char *out, size_t n, int argc, const char **words)
{
    char *argv[32];
    argv[0] = (char *)"cmd";
    for (int i = 0; i < argc; i++)
        argv[i + 1] = (char *)words[i];
    argv[argc + 1] = NULL;
    rw_cli_parser p;
    rw_cli_begin(&p, &help, argc + 1, argv);
    out[0] = '\0';
    size_t used = 0;
    for (int id; (id = rw_cli_next(&p)) != RW_CLI_END;) {
        if (p.missing)
            used += snprintf(out + used, n - used, "missing:%s ", p.text);
        else if (id == RW_CLI_UNKNOWN)
            used += snprintf(out + used, n - used, "?%s ", p.text);
        else if (id == RW_CLI_ARG)
            used += snprintf(out + used, n - used, "arg:%s ", p.value);
        else if (id == RW_CLI_HELP)
            used += snprintf(out + used, n - used, "help ");
        else
            used += snprintf(out + used, n - used, "%d:%s ", id, p.value ? p.value : "");
        assert_true(used < n);
    }
}

#define PARSE(expected, ...)                                              \
    do {                                                                  \
        const char *w_[] = {__VA_ARGS__};                                 \
        char got_[512];                                                   \
        parse(got_, sizeof got_, (int)(sizeof w_ / sizeof w_[0]), w_);    \
        assert_string_equal(got_, expected);                              \
    } while (0)

static void test_value_forms(void **state)
{
    (void)state;
    PARSE("1:d1 1:d2 1:d3 1:d4 ", "--out=d1", "--out", "d2", "-o", "d3", "-od4");
    PARSE("1: ", "--out=");                            /* an empty value is a value */
    PARSE("1:-q ", "--out", "-q");                     /* the next word, whatever it is */
    PARSE("2:a=1 2:b=2 2:a=3 ", "--set", "a=1", "--set=b=2", "--set", "a=3"); /* repeated, in order */
    PARSE("4: 4: 4: 1:x ", "-q", "--quiet", "-qox");   /* a cluster of letters, the last with its value */
}

static void test_arguments_in_order(void **state)
{
    (void)state;
    PARSE("arg:a.yaml 4: arg:b.yaml 1:d ", "a.yaml", "-q", "b.yaml", "-o", "d");
    PARSE("arg:- ", "-");                              /* "-" alone is an argument (stdin) */
    PARSE("4: arg:--help arg:-q arg:x ", "-q", "--", "--help", "-q", "x");
    PARSE("", "--");
}

static void test_abbreviations(void **state)
{
    (void)state;
    PARSE("4: 3:f ", "--qu", "--sw", "f");             /* a unique prefix */
    PARSE("?--s arg:x ", "--s", "x");                  /* set or sweep: ambiguous */
    PARSE("help ", "--help");                          /* an exact name is no prefix */
    PARSE("help ", "-h");
}

static void test_errors(void **state)
{
    (void)state;
    PARSE("?--bogus arg:3 ", "--bogus", "3");          /* an unknown option takes no value */
    PARSE("?--bogus=3 ", "--bogus=3");
    PARSE("?-x ", "-x");
    PARSE("?--quiet=1 ", "--quiet=1");                 /* a value for a flag */
    PARSE("arg:a missing:--out ", "a", "--out");
    PARSE("missing:-o ", "-o");
}

static void test_take_and_restart(void **state)
{
    (void)state;
    char *argv[] = {(char *)"cmd", (char *)"--generate", (char *)"s1002", (char *)"out.txt", (char *)"-q", NULL};
    rw_cli_parser p;
    for (int round = 0; round < 2; round++) { /* a second parse starts afresh */
        rw_cli_begin(&p, &help, 5, argv);
        assert_int_equal(rw_cli_next(&p), O_GEN);
        assert_string_equal(p.value, "s1002");
        assert_string_equal(p.text, "--generate");
        assert_string_equal(rw_cli_take(&p), "out.txt");
        assert_int_equal(rw_cli_next(&p), O_QUIET);
        assert_null(rw_cli_take(&p));
        assert_int_equal(rw_cli_next(&p), RW_CLI_END);
        assert_int_equal(rw_cli_next(&p), RW_CLI_END);
    }
}

static void test_too_many_options(void **state)
{
    (void)state;
    static rw_cli_option big[RW_CLI_MAX_OPTIONS + 1];
    for (int i = 0; i <= RW_CLI_MAX_OPTIONS; i++)
        big[i] = (rw_cli_option){"same", 0, 0, i + 1, NULL, ""};
    char *argv[] = {(char *)"cmd", (char *)"--same", NULL};
    rw_error_clear();
    rw_cli_parser p;
    const rw_cli_help big_help = RW_CLI_HELP_OF(NULL, big, NULL);
    rw_cli_begin(&p, &big_help, 2, argv);
    assert_int_equal(rw_error_code(), RW_EINTERNAL);
    assert_int_equal(rw_cli_next(&p), RW_CLI_UNKNOWN); /* it knows no option */
}

static void test_help_list(void **state)
{
    (void)state;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    const rw_cli_help h = {"Usage: cmd\n", table, RW_CLI_NOPTS(table), "End.\n", "cmd 1.0"};
    rw_cli_print_help(fp, &h);
    fclose(fp);
    /* one column after the widest entry up to 26 characters ("      --set KEY=VALUE", 21);
     * a wider one has its help on the next line */
    assert_string_equal(buf, "Usage: cmd\n"
                             "  -o, --out DIR        output directory\n"
                             "      --set KEY=VALUE  an override\n"
                             "                       (repeatable)\n"
                             "      --sweep FILE     a sweep\n"
                             "  -q, --quiet          no messages\n"
                             "Tools:\n"
                             "      --generate NAME OUT_FILE\n"
                             "                       write one\n"
                             "  -h, --help           this text\n"
                             "  -V, --version        print the version\n"
                             "End.\n");
    free(buf);
}

static void test_numbers(void **state)
{
    (void)state;
    double v = 0;
    assert_int_equal(rw_cli_parse_double("y", " -7.5", &v), 0);
    assert_true(v == -7.5);
    assert_int_equal(rw_cli_parse_double("r", "flat", &v), 0);
    assert_true(isinf(v) && v > 0);
    assert_int_equal(rw_cli_parse_double("r", "-INF", &v), 0);
    assert_true(isinf(v) && v < 0);
    assert_int_equal(rw_cli_parse_double("y", "7mm", &v), RW_EUSAGE);
    assert_string_equal(rw_error_message(), "--y: '7mm' is not a number");
    assert_int_equal(rw_cli_parse_double("y", "nan", &v), RW_EUSAGE);
}

/* rw_cli_next_strict: an option whose value is missing at the end is unknown (its
 * text kept), everything else as rw_cli_next gives it. */
static void test_next_strict(void **state)
{
    (void)state;
    char *argv[] = {(char *)"cmd", (char *)"-q", (char *)"--out", NULL};
    rw_cli_parser p;
    rw_cli_begin(&p, &help, 3, argv);
    assert_int_equal(rw_cli_next_strict(&p), O_QUIET);
    assert_int_equal(rw_cli_next_strict(&p), RW_CLI_UNKNOWN);
    assert_string_equal(p.text, "--out");
    assert_int_equal(rw_cli_next_strict(&p), RW_CLI_END);
}

/* The case commands' parser: the common options land in rw_cli_case, the
 * command's own ones in its handler, a second CONFIG or a missing one is a usage
 * error (exit status 1), a listing handled by the command ends with status 0. */
enum { C_NOISE = 1, C_LIST };

static const rw_cli_option case_table[] = {
    {"noise", 0, 1, C_NOISE, "MM", "noise"},
    {"list", 0, 0, C_LIST, NULL, "a listing"},
    {"set", 0, 1, RW_CLI_CASE_SET, "KEY=VALUE", "override"},
    {"cache", 0, 1, RW_CLI_CASE_CACHE, "DIR", "cache"},
    {"wheel", 0, 1, RW_CLI_CASE_WHEEL, "NAME", "wheel"},
    {"quiet", 'q', 0, RW_CLI_CASE_QUIET, NULL, "quiet"},
};

static const rw_cli_help case_help = RW_CLI_HELP_OF(NULL, case_table, NULL);

static int case_take(void *ctx, const rw_cli_parser *p, int id)
{
    double *noise = ctx;
    if (id == C_NOISE)
        return rw_cli_take_nonneg("t", "--noise needs a number >= 0, got ", p->value, noise);
    return id == C_LIST ? RW_CLI_DONE : RW_CLI_NOT_MINE;
}

static int case_parse(rw_cli_case *c, double *noise, int argc, const char **words)
{
    char *argv[16];
    argv[0] = (char *)"t";
    for (int i = 0; i < argc; i++)
        argv[i + 1] = (char *)words[i];
    memset(c, 0, sizeof *c);
    c->cmd = "t";
    *noise = -1;
    return rw_cli_case_parse(c, &case_help, argc + 1, argv, case_take, noise);
}

static void test_case_commands(void **state)
{
    (void)state;
    static rw_cli_case c;
    double noise;
    const char *ok[] = {"--wheel", "leading_left", "a.yaml", "--set", "x.y=2", "-q", "--noise", "0.5", "--cache", "C"};
    assert_int_equal(case_parse(&c, &noise, 10, ok), RW_CLI_RUN);
    assert_string_equal(c.config, "a.yaml");
    assert_string_equal(c.wheel, "leading_left");
    assert_string_equal(c.cache_dir, "C");
    assert_int_equal(c.quiet, 1);
    assert_int_equal(c.n_overrides, 1);
    assert_true(noise == 0.5);
    const char *two[] = {"a.yaml", "b.yaml"};
    assert_int_equal(case_parse(&c, &noise, 2, two), 1);
    const char *none[] = {"--quiet"};
    assert_int_equal(case_parse(&c, &noise, 1, none), 1);
    const char *unknown[] = {"a.yaml", "--bogus"};
    assert_int_equal(case_parse(&c, &noise, 2, unknown), 1);
    const char *negative[] = {"a.yaml", "--noise", "-1"};
    assert_int_equal(case_parse(&c, &noise, 3, negative), 1);
    assert_true(noise == -1);
    const char *listing[] = {"--list", "--bogus"};
    assert_int_equal(case_parse(&c, &noise, 2, listing), 0);
    const char *help_first[] = {"-h", "--bogus"}; /* the help printed: status 0 */
    assert_int_equal(case_parse(&c, &noise, 2, help_first), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_value_forms),
        cmocka_unit_test(test_arguments_in_order),
        cmocka_unit_test(test_abbreviations),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_take_and_restart),
        cmocka_unit_test(test_too_many_options),
        cmocka_unit_test(test_help_list),
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_case_commands),
        cmocka_unit_test(test_next_strict),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
