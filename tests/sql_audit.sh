#!/usr/bin/env bash
# tests/sql_audit.sh [SRC...] -- every SQL statement in pipeline/*/*.c is a constant:
# values reach SQLite only as bound parameters (issue 9), never pasted into the text.
#
# For each call of sqlite3_prepare_v2, sqlite3_prepare, sqlite3_exec, db_exec and
# db_query, the SQL argument must be a string literal, or a name that the same file
# defines as a literal (`const char *q = "..."`, `static const char x[] = "..."`,
# or an array of literals `... *const name[] = { "...", ... }`). Any use of
# sqlite3_mprintf / sqlite3_snprintf / %q, or an snprintf whose format holds SQL,
# fails too. db.c's wrappers db_exec and db_query pass their caller's SQL on; it is
# checked where they are called. Prints every call it checked, by file, and the ones it refuses.
#
# So that it cannot pass by checking nothing: every call found by the function's name
# alone must be one the parse above took apart (else the parse missed it: FAIL), and
# on pipeline/*/*.c (no SRC given) it must find at least 50 calls. pipeline/ has 63 as
# written (db.c's schema and transaction statements 12, the sweep's init, run, status
# and launchers 38, dfsph-post's 13); 50 leaves room for statements merged or dropped
# in a refactor, while a pattern that stops matching (0 calls) or matches one file's
# calls only (16 at most) fails.
set -u
cd "$(dirname "$0")/.."
MIN=0
[ $# -gt 0 ] && SRC=("$@") || { SRC=(pipeline/*/*.c); MIN=50; }
MIN=$MIN perl -e '
my ($calls, $bad, $named, $missed) = (0, 0, 0, 0);
for my $f (@ARGV) {
    open my $h, "<", $f or die "$f: $!";
    local $/; my $t = <$h>; close $h;
    my $flat = $t; $flat =~ s{/\*.*?\*/}{ }gs;          # comments out
    # names bound to literals in this file
    my %lit;
    while ($flat =~ /\b(\w+)(?:\[\w*\])?\s*=\s*(?:\{\s*)?"/g) { $lit{$1} = 1; }
    my $n = 0;
    my $byname = () = $flat =~ /\b(?:sqlite3_prepare_v2|sqlite3_prepare|sqlite3_exec|db_exec|db_query)\s*\(/g;
    $named += $byname;
    while ($flat =~ /\b(sqlite3_prepare_v2|sqlite3_prepare|sqlite3_exec|db_exec|db_query)\s*\(\s*[^,()]+(?:\([^()]*\))?\s*,\s*([^,]+),/g) {
        my ($fn, $arg) = ($1, $2);
        $n++; $calls++;
        $arg =~ s/^\s+|\s+$//g;
        next if $arg =~ /^"/;
        next if $arg =~ /^const\b/;                        # the definition of db_exec / db_query
        next if $f =~ m{(^|/)db\.c$} && $arg eq "sql";     # their pass-through: checked at the call sites
        (my $name = $arg) =~ s/\[.*\]$//;
        next if $lit{$name};
        my $line = 1 + (substr($flat, 0, pos($flat)) =~ tr/\n//);
        print "  $f:$line: $fn with SQL from \"$arg\", not a literal  FAIL\n"; $bad++;
    }
    while ($flat =~ /(sqlite3_mprintf|sqlite3_snprintf|sqlite3_vmprintf|%q|%Q|%w)/g) {
        my $line = 1 + (substr($flat, 0, pos($flat)) =~ tr/\n//);
        print "  $f:$line: SQL built by formatting ($1)  FAIL\n"; $bad++;
    }
    while ($flat =~ /\b(s?n?printf|sb_printf)\s*\([^;]*?"[^"]*\b(SELECT|INSERT|UPDATE|DELETE|REPLACE)\b[^"]*%[^"]*"/g) {
        my $line = 1 + (substr($flat, 0, pos($flat)) =~ tr/\n//);
        print "  $f:$line: a formatted string with SQL and a value in it ($2)  FAIL\n"; $bad++;
    }
    printf "  %-28s %3d SQL calls\n", $f, $n if $n;
    if ($n != $byname) {
        print "  $f: $byname calls by name, $n of them parsed: the audit skipped some  FAIL\n"; $missed++;
    }
}
print "  $calls calls to SQLite ($named by name), $bad not constant SQL\n";
my $short = $calls == 0 || $calls < $ENV{MIN};
print "  $calls SQL calls found, at least " . ($ENV{MIN} || 1) . " expected: the audit checked (almost) nothing  FAIL\n"
    if $short;
exit($bad || $missed || $short ? 1 : 0);
' "${SRC[@]}"
