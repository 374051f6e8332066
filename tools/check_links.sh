#!/usr/bin/env bash
# Checks that every relative link in the repository's Markdown files (README.md, docs/, and
# the others outside build folders) points at a file or folder that exists, so the docs never
# cite a file the repository does not have. Web links (http:, https:, mailto:) and in-page
# anchors (#...) are not checked; for `file.md#part` only the file is.
#
# Usage: tools/check_links.sh   (run by `make lint`)
set -euo pipefail
cd "$(dirname "$0")/.."

files=$(find . \( -name target -o -name out -o -name .git -o -name node_modules \) -prune -o -name '*.md' -print | sort)
# perl is part of every Debian system (perl-base is essential). For each file: skip fenced
# code blocks and `code spans`, then take the destination of [text](dest), ![alt](dest) and
# [label]: dest.
perl -e '
  my $bad = 0;
  for my $file (@ARGV) {
    open(my $fh, "<", $file) or die "cannot read $file: $!\n";
    (my $dir = $file) =~ s{/[^/]*$}{};
    my ($fenced, $after_blank) = (0, 1);
    while (my $line = <$fh>) {
      if ($line =~ /^\s*(```|~~~)/) { $fenced = !$fenced; next; }
      next if $fenced;
      # A "[label]: dest" definition starts a paragraph; inside one it is plain text.
      my $may_define = $after_blank;
      $after_blank = $line =~ /^\s*$/;
      $line =~ s/`[^`]*`//g;
      my @dest = ($line =~ /\]\(\s*<?([^)\s>]+)>?(?:\s+"[^"]*")?\s*\)/g);
      push @dest, $1 if $may_define && $line =~ /^\s*\[[^\]]+\]:\s*<?(\S+?)>?(\s|$)/;
      for my $d (@dest) {
        next if $d =~ m{^([a-z][a-z0-9+.-]*:|#)}i;
        (my $path = $d) =~ s/#.*//;
        $path =~ s/%20/ /g;
        my $target = $path =~ m{^/} ? $path : "$dir/$path";
        next if -e $target;
        print "$file:$.: link to $d, which does not exist ($target)\n";
        $bad++;
      }
    }
  }
  if ($bad) { print "$bad dead link(s): fix the path or remove the link\n"; exit 1; }
  printf "links: every relative link in %d Markdown files resolves\n", scalar @ARGV;
' $files
