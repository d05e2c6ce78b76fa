/* The seven Soma-cube pieces: cells in units of the cube edge, in the piece
 * frame (origin at the centre of cell (0,0,0), axes along the cell axes). */
#ifndef SOMA_H
#define SOMA_H

#ifdef __cplusplus
extern "C" {
#endif

#define SOMA_NUM_PIECES 7
#define SOMA_MAX_CELLS 4

typedef struct {
    char name;                          /* 'V' 'L' 'T' 'Z' 'A' 'B' 'P' */
    int num_cells;                      /* 3 for V, else 4 */
    int cells[SOMA_MAX_CELLS][3];       /* integer cell coordinates */
} soma_piece_t;

/* All seven, in the order V L T Z A B P. */
extern const soma_piece_t SOMA_PIECES[SOMA_NUM_PIECES];

/* The piece named c, or NULL for an unknown name. */
const soma_piece_t *soma_piece(char name);

/* Centre of mass in the piece frame, in units of the cube edge (uniform density). */
void soma_com_cells(const soma_piece_t *p, double com[3]);

#ifdef __cplusplus
}
#endif
#endif
