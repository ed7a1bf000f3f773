/* uk_fs — small file-system helpers shared by the programs. */
#ifndef UK_FS_H
#define UK_FS_H

#include <stdio.h>

/* Create folder `dir` and its parents (like mkdir -p). */
int uk_fs_mkdirs(const char *dir);

/* Create the folder that will hold file `path` (nothing for a bare file name). */
int uk_fs_mkdirs_for(const char *path);

/* Write a file atomically: uk_fs_tmp_open opens "<path>.tmp" for writing
 * (*tmp gets its name, to pass on); uk_fs_tmp_commit closes it and renames it
 * to <path>, or removes it when writing failed.  Both free *tmp on failure;
 * commit frees it always.  UK_ERR_IO naming <path>. */
int uk_fs_tmp_open(const char *path, FILE **f, char **tmp);
int uk_fs_tmp_commit(const char *path, FILE *f, char *tmp);

#endif
