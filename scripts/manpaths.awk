# scripts/manpaths.awk - a manual page as `make install` installs it: the
# placeholders of the page in the source tree replaced by this install's
# paths.  The pages say PREFIX/share/towtank/... (the example config, the
# calibration records, the default vehicle) and explain PREFIX once in
# FILES (a line ".I PREFIX"); installed, they said PREFIX literally, so a
# reader had to know where the lab had installed towtank.  Each
# "PREFIX/share/towtank" becomes ENVIRON["sharedir"] (SHAREDIR, which
# may be set apart from PREFIX) and the ".I PREFIX" line
# ENVIRON["prefix"].  The values come from the environment, not from
# make's command line, and are put in by index and substr, not gsub: a
# PREFIX with a '&' or a backslash was sed's (and gsub's).  In the page
# they are roff text: a backslash is \e, a '-' \- (a path copied from
# the terminal keeps its hyphen-minus), a blank "\ " (one argument of .I
# or .IR: .IR joins its arguments without blanks) and a '"' \(dq.  A tab
# or a newline has no roff text: make install refuses a PREFIX or
# SHAREDIR with one before it runs this.
# tests/t_man.sh checks that the source pages use no other PREFIX form,
# tests/t_install.sh that an installed page names none.

# roff(s): s as roff text in a macro argument
function roff(s,    out, i, c) {
	out = ""
	for (i = 1; i <= length(s); i++) {
		c = substr(s, i, 1)
		if (c == "\\")
			out = out "\\e"
		else if (c == "-")
			out = out "\\-"
		else if (c == " ")
			out = out "\\ "
		else if (c == "\"")
			out = out "\\(dq"
		else
			out = out c
	}
	return out
}

# subst(s, from, to): every from in s replaced by to, as text
function subst(s, from, to,    out, i) {
	out = ""
	while ((i = index(s, from)) > 0) {
		out = out substr(s, 1, i - 1) to
		s = substr(s, i + length(from))
	}
	return out s
}

BEGIN {
	if (ENVIRON["prefix"] == "" || ENVIRON["sharedir"] == "") {
		print "manpaths.awk: prefix and sharedir must be set in the environment" > "/dev/stderr"
		exit 1
	}
	share = roff(ENVIRON["sharedir"])
	prefix = roff(ENVIRON["prefix"])
}
$0 == ".I PREFIX" { print ".I " prefix; next }
{ print subst($0, "PREFIX/share/towtank", share) }
