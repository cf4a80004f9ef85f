"""Teaching: the learning rules, the teachers, lessons, recordings, replay and datasets."""
