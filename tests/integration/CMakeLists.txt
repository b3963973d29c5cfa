# Integration tests (replay, sim scenarios, kernel-path tests), one subfolder per area.
hesa_add_subfolders()
