#!/usr/bin/env python3
"""No function in src/ longer than the limit (default 80 lines, the braces and any lambdas inside
it included), measured with Universal Ctags (Debian's `universal-ctags`, installed by
scripts/setup): each function definition's `line` to its `end`.

Usage: check_function_length.py REPO_ROOT [--limit N] [--histogram]
Prints every function over the limit as `file:line: name is N lines (limit L)` and exits 1 if there
is any; --histogram prints the distribution of function lengths too.
"""
import argparse
import collections
import os
import shutil
import subprocess
import sys

SOURCE_SUFFIXES = ('.cpp', '.hpp', '.h', '.cc')


def source_files(root):
    """The C++ files under src/, tracked by git when the root is a checkout, else every one on disk."""
    try:
        out = subprocess.run(['git', '-C', root, 'ls-files', '-z', '--', 'src'], check=True,
                             capture_output=True).stdout.decode()
        files = [f for f in out.split('\0') if f.endswith(SOURCE_SUFFIXES)]
        if files:
            return files
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for base, _, names in os.walk(os.path.join(root, 'src')):
        files += [os.path.relpath(os.path.join(base, n), root) for n in names if n.endswith(SOURCE_SUFFIXES)]
    return sorted(files)


def function_spans(root, files):
    """(file, first line, last line, name) of every function definition ctags finds."""
    ctags = shutil.which('ctags')
    if not ctags:
        sys.exit('check_function_length: Universal Ctags (`ctags`) not found; scripts/setup installs universal-ctags')
    version = subprocess.run([ctags, '--version'], capture_output=True, text=True).stdout
    if 'Universal Ctags' not in version:
        sys.exit(f'check_function_length: {ctags} is not Universal Ctags (needs its end: field): {version.splitlines()[:1]}')
    out = subprocess.run([ctags, '-f', '-', '--languages=C++', '--kinds-C++=f', '--fields=+ne', '--language-force=C++']
                         + files, cwd=root, check=True, capture_output=True, text=True).stdout
    spans = []
    for row in out.splitlines():
        cols = row.split('\t')
        fields = dict(c.split(':', 1) for c in cols[3:] if ':' in c)
        if 'line' in fields and 'end' in fields:
            spans.append((cols[1], int(fields['line']), int(fields['end']), cols[0]))
    return spans


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('root')
    parser.add_argument('--limit', type=int, default=80)
    parser.add_argument('--histogram', action='store_true')
    args = parser.parse_args()
    spans = function_spans(args.root, source_files(args.root))
    if not spans:
        sys.exit('check_function_length: ctags found no function in src/ (wrong root?)')
    long_ones = sorted(((end - line + 1, f, line, name) for f, line, end, name in spans if end - line + 1 > args.limit),
                       reverse=True)
    if args.histogram:
        bins = collections.Counter(min((end - line + 1 - 1) // 20, 10) for _, line, end, _ in spans)
        for b in range(11):
            label = f'{20 * b + 1}-{20 * b + 20}' if b < 10 else '201+'
            print(f'{label:>8} lines: {bins.get(b, 0)}')
    for length, f, line, name in long_ones:
        print(f'{f}:{line}: {name} is {length} lines (limit {args.limit})')
    print(f'check_function_length: {len(spans)} functions, {len(long_ones)} over {args.limit} lines')
    return 1 if long_ones else 0


if __name__ == '__main__':
    sys.exit(main())
