# Host simulator and host command-line tools.
