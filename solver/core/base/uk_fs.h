/* uk_fs — small file-system helpers shared by the programs. */
#ifndef UK_FS_H
#define UK_FS_H

/* Create folder `dir` and its parents (like mkdir -p). */
int uk_fs_mkdirs(const char *dir);

/* Create the folder that will hold file `path` (nothing for a bare file name). */
int uk_fs_mkdirs_for(const char *path);

#endif
