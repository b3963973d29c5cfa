# Integration tests (replay, sim scenarios) are added by the issues that build those parts.
