/* uk_fs — small file-system helpers shared by the programs. */
#ifndef UK_FS_H
#define UK_FS_H

/* Create folder `dir` and its parents (like mkdir -p). */
int uk_fs_mkdirs(const char *dir);

/* Create the folder that will hold file `path` (nothing for a bare file name). */
int uk_fs_mkdirs_for(const char *path);

/* An exclusive lock on output `path`: the lock file "<path>.lock" (holding
 * this process's id), locked with flock.  UK_ERR_IO naming the file and the
 * holder when another process has it: two runs never write one output.
 * *fd receives the lock (release with uk_fs_unlock). */
int uk_fs_lock(const char *path, int *fd);

/* Remove the lock file and release the lock (fd < 0: nothing). */
void uk_fs_unlock(const char *path, int *fd);

#endif
