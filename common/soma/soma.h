/* The seven Soma-cube pieces, the default parts of every scene (part.h):
 * cells in units of the cube edge, in the piece frame (origin at the centre
 * of cell (0,0,0), axes along the cell axes). */
#ifndef SOMA_H
#define SOMA_H

#include "soma/part.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SOMA_NUM_PIECES 7
#define SOMA_MAX_CELLS 4

typedef part_t soma_piece_t;

/* All seven, in the order V L T Z A B P (V has 3 cells, the others 4). */
extern const soma_piece_t SOMA_PIECES[SOMA_NUM_PIECES];

/* The Soma piece named c, or NULL for any other name. Scenes may define
 * other parts: code that draws or plans a scene's piece asks the scene's
 * part set (part_set_find), not this. */
const soma_piece_t *soma_piece(char name);

/* The pieces' material (wood) and the default cell edge: the sim's bodies and
 * the executive's payload model both use them. */
#define SOMA_DENSITY_KG_M3 700.0
#define SOMA_CUBE_EDGE_DEFAULT_M 0.030

/* Mass of piece p with cell edge cube_m of uniform density [kg]. */
double soma_piece_mass_kg(const soma_piece_t *p, double cube_m, double density_kg_m3);

/* Centre of mass in the piece frame, in units of the cube edge (uniform density). */
void soma_com_cells(const soma_piece_t *p, double com[3]);

#ifdef __cplusplus
}
#endif
#endif
