/* railwear — subcommands of the command line (`railwear <command> ...`).
 *
 * Each takes the arguments after the command name (argv[0] is the command name)
 * and returns a process exit status (0 ok, 1 usage, 2 bad input, 3 numerical,
 * 4 I/O, 130/143 interrupted); `--help` prints its own usage.  main.c dispatches
 * through a table {name, function, one-line help}. */
#ifndef RAILWEAR_COMMANDS_H
#define RAILWEAR_COMMANDS_H

/* One wheel–rail contact, computed and printed (src/cli/rw_cmd_contact.c). */
int rw_cmd_contact(int argc, char **argv);
/* The contact patches of a wheelset from real profiles (src/cli/rw_cmd_contact_profiles.c):
 * railwear contact --wheel FILE --rail FILE ...; 0, or the error (rw_cmd_contact prints it). */
int rw_contact_profiles_run(int argc, char **argv);
/* Profile tools: generate, inspect, reference dimensions (src/cli/rw_cmd_profile.c). */
int rw_cmd_profile(int argc, char **argv);
/* Check a measured track-irregularity record, its PSD figure (src/cli/rw_cmd_irregularity.c). */
int rw_cmd_irregularity(int argc, char **argv);
/* Merge the summary.json of the tasks of a sweep into one CSV (src/cli/rw_cmd_collect.c). */
int rw_cmd_collect(int argc, char **argv);

/* The discrepancy workflow: gap to measurements, missing effect (src/cli/rw_cmd_diagnose.c). */
int rw_cmd_diagnose(int argc, char **argv);
/* Measured-like data from a case with an effect switched on (src/cli/rw_cmd_synth.c). */
int rw_cmd_synth(int argc, char **argv);
/* Sections of a line recognised from a curvature CSV or coordinates (src/cli/rw_cmd_line.c). */
int rw_cmd_line(int argc, char **argv);

#endif
