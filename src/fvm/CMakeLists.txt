# filled in by the fvm work
