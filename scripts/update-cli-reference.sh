#!/bin/sh
# Rewrites the option reference at the end of docs/cli.md from the CLI's own --help texts
# (tst_cliusage fails when the page and the program disagree).
# Usage: scripts/update-cli-reference.sh [path/to/markerlabel-cli]
set -eu
cd "$(dirname "$0")/.."
cli=${1:-build/app/cli/markerlabel-cli}
page=docs/cli.md
marker='## Option reference'
tmp=$(mktemp)
sed "/^$marker\$/,\$d" "$page" >"$tmp"
{
    echo "$marker"
    echo
    echo "Each command's \`--help\`, as the program prints it."
    for command in annotate bag-info merge report summary demo export import-yolo sweep assist; do
        echo
        echo "### $command"
        echo
        echo '```text'
        "$cli" "$command" --help
        echo '```'
    done
} >>"$tmp"
mv "$tmp" "$page"
